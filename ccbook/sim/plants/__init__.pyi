"""The public names of ``ccbook.sim.plants``, for lazy_loader and type checkers."""

from ._bilinear import BilinearPlant, EtExamplePlant, IpExamplePlant, et_example_lpv
from ._linear import LinearPlant, require_controllable
from ._omr import OmrModel, OmrPlant
from ._omr_signals import OmrPerturbation, TanhSteps
from ._pendulum import Pendulum
from ._unicycle import TrackingErrorPlant, Unicycle

__all__ = [
    "BilinearPlant",
    "EtExamplePlant",
    "IpExamplePlant",
    "LinearPlant",
    "OmrModel",
    "OmrPerturbation",
    "OmrPlant",
    "Pendulum",
    "TanhSteps",
    "TrackingErrorPlant",
    "Unicycle",
    "et_example_lpv",
    "require_controllable",
]
