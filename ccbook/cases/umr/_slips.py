"""The slips of the chapter-7 runs at the extremes of the admissible set, as a disturbance kernel."""

from __future__ import annotations

import math
from typing import NamedTuple

from ccbook._validation import as_nonnegative
from ccbook.sim._kernels import KernelDisturbance, kernel

__all__ = ["ExtremeSlip", "ExtremeSlipModel", "extreme_slip_value"]


@kernel
def extreme_slip_value(dist, t, x, w):
    """W = (±d_max, ±d_max): square waves of sin(4.4 t) and sin(2.8 t + 1) (+ where they are ≥ 0)."""
    m = dist.d_max
    w[0] = m if math.sin(4.4 * t) >= 0 else -m
    w[1] = m if math.sin(2.8 * t + 1.0) >= 0 else -m


class ExtremeSlipModel(NamedTuple):
    """The numbers of :class:`ExtremeSlip`: the slip bound d_max."""

    d_max: float
    value = extreme_slip_value


class ExtremeSlip(KernelDisturbance):
    """Square-wave slips d_i = ±d_max (the extremes of the admissible set), at 0.7 and 0.45 Hz."""

    q = 2

    def __init__(self, d_max: float):
        self.d_max = as_nonnegative("d_max", d_max)
        self.kernel = ExtremeSlipModel(self.d_max)
