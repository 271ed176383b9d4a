"""What drives and what measures a run of case ``umr-et`` (section 8.4): the slips and Table 4's rows."""

from __future__ import annotations

import math

import numpy as np

from ccbook.sim.disturbances import Sinusoid
from ccbook.sim.unicycle import tracking_errors

__all__ = ["Slips", "tracking_table"]


class Slips(Sinusoid):
    """The thesis's slips d1 = k(0.01 cos t + 0.01), d2 = k(0.02 sin t + 0.01), k = d_max/0.03 (max d_max).

    Chapter 7's printed slips (k = 1), scaled: sinusoids (cos t = sin(t + π/2)).
    """

    def __init__(self, d_max: float):
        self.k = k = d_max / 0.03
        amplitude, bias = [0.01 * k, 0.02 * k], [0.01 * k, 0.01 * k]
        super().__init__(amplitude, [1.0, 1.0], bias=bias, phase=[math.pi / 2, 0.0])


def tracking_table(traj, reference) -> dict:
    """Table 4's rows from a run: max, min, mean over time of |e_θ| [deg] and ‖(x_d − x, y_d − y)‖ [m].

    Parameters
    ----------
    traj : Trajectory
        A unicycle run (poses x, y, θ in ``traj.x``).
    reference : Reference
        Its reference (``pose(t)``).

    Returns
    -------
    dict
        ``{"e_theta_deg": {...}, "e_xy_m": {...}}``, each with ``max``, ``min`` and ``mean``.
    """
    ref = reference.pose(traj.t)
    e_theta = np.degrees(np.abs(tracking_errors(traj.x, ref)[:, 0]))
    e_xy = np.hypot(ref[:, 0] - traj.x[:, 0], ref[:, 1] - traj.x[:, 1])
    return {
        k: {"max": float(v.max()), "min": float(v.min()), "mean": float(v.mean())}
        for k, v in (("e_theta_deg", e_theta), ("e_xy_m", e_xy))
    }
