"""The public names of ``ccbook.sim``, for lazy_loader and type checkers."""

from ._controllers import Linear, SampleAndHold, SaturatedLinear, dead_zone, saturation
from ._decoupled import Decoupled
from ._disturbances import Constant, RandomPiecewise, Sinusoid, WorstCase, Zero
from ._engine import Trajectory, metrics
from ._unicycle import (
    B,
    Lemniscate,
    Sine,
    error_matrix,
    error_rates,
    slip_matrix,
    tracking_errors,
    virtual_inputs,
)
from ._unicycle_lpv import SINC_MIN, f_max, rho_ranges, umr_lpv

__all__ = [
    "B",
    "Constant",
    "Decoupled",
    "Lemniscate",
    "Linear",
    "RandomPiecewise",
    "SINC_MIN",
    "SampleAndHold",
    "SaturatedLinear",
    "Sine",
    "Sinusoid",
    "Trajectory",
    "WorstCase",
    "Zero",
    "dead_zone",
    "error_matrix",
    "error_rates",
    "f_max",
    "metrics",
    "rho_ranges",
    "saturation",
    "slip_matrix",
    "tracking_errors",
    "umr_lpv",
    "virtual_inputs",
]
