"""What drives and what measures a run of case ``umr-et`` (section 8.4): the slips and Table 4's rows."""

from __future__ import annotations

import math

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.sim._disturbances import Sinusoid
from ccbook.sim._unicycle import tracking_errors

__all__ = ["Slips", "tracking_table", "update_modes", "update_counts"]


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


def update_modes(traj) -> np.ndarray:
    """The mode of each update of a run of the switched law (120): 0 event-triggered (73), 1 periodic.

    Parameters
    ----------
    traj : Trajectory
        A run of ``switched`` (it records the signal ``mode``, the mode of the last update).

    Returns
    -------
    ndarray of int, shape (m,)
        One entry per instant of ``traj.updates``.
    """
    if "mode" not in traj.signals:
        raise InvalidInput(
            "traj", sorted(traj.signals), "has no signal 'mode': not a run of the switched law"
        )
    idx = np.searchsorted(traj.t, traj.updates)
    if idx.size and (idx.max() >= traj.t.size or not np.allclose(traj.t[idx], traj.updates)):
        raise InvalidInput("traj", traj.updates.size, "has update instants that are not samples of the run")
    return np.asarray(traj.signals["mode"])[idx].astype(int)


def update_counts(traj) -> dict:
    """``{"event": n, "periodic": m}``: updates sent outside ℰ(P) by (73) and inside it every h̄."""
    modes = update_modes(traj)
    return {"event": int(np.sum(modes == 0)), "periodic": int(np.sum(modes == 1))}
