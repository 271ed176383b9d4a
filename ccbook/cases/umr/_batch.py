"""The falsification hook of ``umr-lemniscate`` and ``umr-sine``: the certified loop as a BatchModel.

The runs are the case's own closed loop: the unicycle (96) on the pose (x, y, θ) with the wheel limits
inside the plant, the tracking law (106) of the case's controller, the slips as the disturbance
(|d_i| ≤ d_max). The certificate lives on the tracking errors, so the monitor (:class:`TrackingMonitor`)
reads them off the pose and the reference at t with the one error kernel (97),
:func:`ccbook.sim._unicycle.pose_errors`: the level eᵀRe of ℰ(R), the workspace faces on (x, y), the
commanded wheel speeds over (v_max, ω_max), and the greedy slips, the signs that raise eᵀRe fastest.
Runs start on the boundary of ℰ(R), mapped to poses at t = 0 (:func:`ccbook.sim._unicycle.pose_of_errors`),
the aimed ones at an instant of the reference's period (``starts_at``: (99) moves with v_d, ω_d, and
the law pushes outwards only where the reference turns).

Notes
-----
Greedy slips. With (99), ∂ė/∂d1 = ω(−1, e3, −e2) and ∂ė/∂d2 = v(0, −1, 0), so d(eᵀRe)/dt gains
2ω(−r1 + e3 r2 − e2 r3) d1 − 2v r2 d2 with r = Re. The wheel speeds are those of the law's last call,
rebuilt from its signals (τ = u0 + u_I and e1, :data:`ccbook.methods.ism._unit_vector.SIGNALS`) by
(100) with the reference speeds at t (the wheel limits do not change their signs).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel, ellipsoid_boundary
from ccbook.methods.ism._unit_vector import SIGNALS, rows
from ccbook.sim._kernels import kernel
from ccbook.sim._unicycle import CurveModel, pose_errors, pose_of_errors, reference_model, wheels

__all__ = ["umr_model", "TrackingMonitor"]

_E1, _U0, _UI = (SIGNALS.index(name) for name in ("e1", "u0_1", "uI_1"))


@kernel
def _level(R, e1, e2, e3):
    """Re and the level eᵀRe of the errors e; returns (r1, r2, r3, level)."""
    R0, R1, R2 = R
    r1 = R0[0] * e1 + R0[1] * e2 + R0[2] * e3
    r2 = R1[0] * e1 + R1[1] * e2 + R1[2] * e3
    r3 = R2[0] * e1 + R2[1] * e2 + R2[2] * e3
    return r1, r2, r3, e1 * r1 + e2 * r2 + e3 * r3


@kernel
def tracking_checks(mon, t, x, sig, out):
    """The level eᵀRe of the errors (97) of the pose x at t and the largest workspace face b x.

    The faces are |x| ≤ x_wall, |y| ≤ y_wall: b x = ±x/x_wall, ±y/y_wall (``inv_x`` = 1/x_wall).
    """
    xd, yd, thd, _, _ = reference_model(mon.ref, t)
    e1, e2, e3 = pose_errors(x[0], x[1], x[2], xd, yd, thd)
    out[0] = _level(mon.R, e1, e2, e3)[3]
    out[1] = max(abs(mon.inv_x * x[0]), abs(mon.inv_y * x[1]))


@kernel
def tracking_input(mon, u, sig):
    """max(|v|/v_max, |ω|/ω_max) of the commanded wheel speeds."""
    return max(0.0, abs(u[0]) / mon.v_max, abs(u[1]) / mon.omega_max)


@kernel
def tracking_greedy(mon, t, x, sig, g):
    """The signs of (d1, d2) that raise eᵀRe fastest (module notes)."""
    xd, yd, thd, vd, omd = reference_model(mon.ref, t)
    e1, e2, e3 = pose_errors(x[0], x[1], x[2], xd, yd, thd)
    r1, r2, r3, _ = _level(mon.R, e1, e2, e3)
    v, om = wheels(sig[_E1], sig[_U0] + sig[_UI], sig[_U0 + 1] + sig[_UI + 1], vd, omd)
    a = om * (-r1 + e3 * r2 - e2 * r3)
    c = -v * r2
    g[0] = 1.0 if a > 0 else (-1.0 if a < 0 else 0.0)
    g[1] = 1.0 if c > 0 else (-1.0 if c < 0 else 0.0)


class TrackingMonitor(NamedTuple):
    """ℰ(R) on the errors of the pose from the reference ``ref``, the walls, the wheel limits.

    R is a tuple of its three rows (floats, like every number here: a NamedTuple without arrays
    costs a compiled call nothing to pass), ``inv_x``, ``inv_y`` the reciprocals of the walls.
    """

    ref: CurveModel
    R: tuple
    inv_x: float
    inv_y: float
    v_max: float
    omega_max: float
    checks = tracking_checks
    input = tracking_input
    greedy = tracking_greedy


def umr_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of the falsification harness for the chapter-7 cases (module notes)."""
    ref = case.reference(setting)
    ref0 = np.array(ref(0.0)[:3])
    R = np.ascontiguousarray(design.matrices["R"], dtype=float)
    xw, yw = setting["x_wall"], setting["y_wall"]
    b = np.array([[1 / xw, 0, 0], [-1 / xw, 0, 0], [0, 1 / yw, 0], [0, -1 / yw, 0]], dtype=float)
    u_max = np.array([setting["v_max"], setting["omega_max"]], dtype=float)

    def starts(rng, count):
        return pose_of_errors(ellipsoid_boundary(R, rng, count), ref0)

    def starts_at(rng, times):
        errors = ellipsoid_boundary(R, rng, len(times))
        return np.vstack([pose_of_errors(e, ref(float(t))[:3]) for e, t in zip(errors, times)])

    return BatchModel(
        name=case.name,
        x0=np.asarray(setting["pose0"], float),
        starts=starts,
        b=b,
        plants=(case.plant(setting),),
        law=lambda step: case._controller(design, dict(setting, dt=step)),
        monitor=TrackingMonitor(ref.kernel, rows(R), 1 / xw, 1 / yw, *u_max),
        w_bound=np.full(2, float(setting["d_max"])),
        dt=setting["dt"],
        t_final=setting["t_final"],
        setting=dict(setting),
        starts_at=starts_at,
        start_span=float(ref.period),
    )
