"""Case ``ip-example`` (chapter 4, section 4.4): interval predictor + MPC switched control.

``_params`` (the parameter declarations), ``_case`` (design, runs), ``_view`` (Figures 15–18 and the
Explore drawing), ``_recheck`` (the Explore panel's first stage: the previous design judged at a new
setting), ``_batch`` (the falsification hook in the coordinates of the certificate).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
