"""LMI layer: the ``LmiProgram`` machinery (cvxpy), the shared set conditions and the ``Design`` record.

Also the inscribed ellipsoid of a polytope; every returned point is re-checked with numpy.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
