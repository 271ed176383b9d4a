"""Views layer: drawing primitives (``plotting``, tubes, tables, ...) and the ipywidgets Explore panel.

Each case's own drawing is its folder's ``view`` module (``ccbook.cases.<name>.view``), built on these.
Only ``views._panel`` (and its ``views._controls``) imports ipywidgets.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
