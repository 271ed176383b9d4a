"""Cases ``umr-lemniscate`` and ``umr-sine`` (chapter 7): unicycle tracking with the unit-vector ISM.

``_params`` (the parameter declarations of both), ``_case`` (one class for both references: Theorem 4,
runs), ``_view`` (Figures 33–41 and the Explore drawing), ``_batch`` (the falsification hook).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
