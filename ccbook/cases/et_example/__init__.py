"""Case ``et-example`` (chapter 5, section 5.4): event-triggered and periodic sampled control.

``_case`` (parameters, the chain of Lemmas 7–9, runs), ``_view`` (Figures 20–22 and the Explore drawing),
``_batch`` (the falsification hook).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
