"""The plant catalogue: each model's right-hand side f(t, x, u, w), written once as a kernel.

Every plant is an engine plant (``plant(t, x, u, w) -> dx`` on tuples of floats, attributes ``n``
states, ``p`` inputs, ``q`` disturbances; :mod:`ccbook.sim._engine`) whose numbers are a NamedTuple
``plant.kernel`` stepped by one compiled function (:mod:`ccbook.sim._kernels`). One module per model:
:mod:`~ccbook.sim.plants._linear` (ẋ = Ax + Bσ(u) + Dw, and the controllability check every design
needs), :mod:`~ccbook.sim.plants._pendulum` (chapter 3), :mod:`~ccbook.sim.plants._bilinear` (the
examples of sections 4.4 and 5.4), :mod:`~ccbook.sim.plants._omr` (the omnidirectional robot of chapter 6,
with its references and perturbation in :mod:`~ccbook.sim.plants._omr_signals`).
examples of sections 4.4 and 5.4), :mod:`~ccbook.sim.plants._unicycle` (chapters 7 and 8: the pose (96)
and the tracking errors (99)).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
