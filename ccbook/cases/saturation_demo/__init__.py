"""Case ``saturation-demo`` (chapter 2): the largest invariant ellipsoid under input saturation.

``_case`` (parameters, design, runs, figures and the Explore drawing), ``_batch`` (the falsification hook).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
