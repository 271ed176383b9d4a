"""Closed loops, compiled: one loop for every plant and law of every chapter (single runs and batches).

:func:`simulate` is the one place that chooses how a closed loop runs: compiled (:mod:`._compiled`)
when the plant, the law and the disturbance carry kernels (:mod:`ccbook.sim._kernels`), the plain
Python engine :func:`ccbook.sim._engine.simulate` otherwise (a plant or law of the reader's own).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
