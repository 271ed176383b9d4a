"""Core layer: sets (ellipsoids, polytopes), interval arithmetic, LPV descriptions, compiled affine maps.

numpy and scipy only: nothing here imports cvxpy, matplotlib or ipywidgets (a contract checks it).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
