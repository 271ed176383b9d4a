"""Case ``pendulum`` (chapter 3, section 3.4): ISM + attractive ellipsoids on the perturbed pendulum.

``_case`` (parameters, design, runs), ``_view`` (Figures 5–13 and the Explore drawing), ``_batch`` (the
falsification hook).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
