"""Closed loops, compiled: one loop for every plant and law of every chapter (single runs and batches).

:func:`simulate` is the one place that chooses how a closed loop runs: compiled (:mod:`.compiled`)
when the plant, the law and the disturbance carry kernels (:mod:`ccbook.sim.kernels`), the plain
Python engine :func:`ccbook.sim.engine.simulate` otherwise (a plant or law of the reader's own).
"""

from ccbook.loops.simulate import compiled_path, simulate

__all__ = ["simulate", "compiled_path"]
