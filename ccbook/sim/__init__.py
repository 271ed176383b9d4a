"""Simulation layer: the closed-loop engine, the plant catalogue, generic controllers and disturbances.

Plain floats and numpy; no cvxpy, no plotting.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
