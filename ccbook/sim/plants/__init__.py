"""The plant catalogue: each model's right-hand side f(t, x, u, w), written once as a kernel.

Every plant is an engine plant (``plant(t, x, u, w) -> dx`` on tuples of floats, attributes ``n``
states, ``p`` inputs, ``q`` disturbances; :mod:`ccbook.sim.engine`) whose numbers are a NamedTuple
``plant.kernel`` stepped by one compiled function (:mod:`ccbook.sim.kernels`). One module per model:
:mod:`~ccbook.sim.plants.linear` (ẋ = Ax + Bσ(u) + Dw, and the controllability check every design
needs), :mod:`~ccbook.sim.plants.pendulum` (chapter 3), :mod:`~ccbook.sim.plants.bilinear` (the
examples of sections 4.4 and 5.4), :mod:`~ccbook.sim.plants.omr` (the omnidirectional robot of chapter 6,
with its references and perturbation in :mod:`~ccbook.sim.plants.omr_signals`).
examples of sections 4.4 and 5.4), :mod:`~ccbook.sim.plants.unicycle` (chapters 7 and 8: the pose (96)
and the tracking errors (99)).
"""

from ccbook.sim.plants.bilinear import BilinearPlant, EtExamplePlant, IpExamplePlant, et_example_lpv
from ccbook.sim.plants.linear import LinearPlant, require_controllable
from ccbook.sim.plants.omr import OmrModel, OmrPlant
from ccbook.sim.plants.pendulum import Pendulum
from ccbook.sim.plants.unicycle import TrackingErrorPlant, Unicycle

__all__ = [
    "LinearPlant",
    "Pendulum",
    "OmrModel",
    "OmrPlant",
    "BilinearPlant",
    "IpExamplePlant",
    "EtExamplePlant",
    "et_example_lpv",
    "require_controllable",
    "Unicycle",
    "TrackingErrorPlant",
]
