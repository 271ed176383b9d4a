"""The falsification hook of ``umr-lemniscate`` and ``umr-sine``: the certified loop as a BatchModel.

State of a run: X = (e1, e2, e3, x, y, θ, t). The errors are integrated with (99) and the pose with
(96) side by side (two Euler discretisations of one loop, consistent to O(dt)); the time is a state
because the reference speeds v_d(t), ω_d(t) enter (99). ℰ(R) acts on the errors only (R padded with
zeros), the workspace faces on (x, y), the input bound is (v_max, ω_max) on the commanded wheel
speeds, the slips are the disturbance (|d_i| ≤ d_max; D points where −ω d1 and −v d2 push the
errors), and the starts lie on the boundary of ℰ(R) with the matching pose at t = 0.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi.record import Design
from ccbook.methods.ism.batch_tracking import BatchTrackingIsm
from ccbook.methods.ism.unit_vector import UnitVectorGain
from ccbook.sim.batch import BatchModel, clip, ellipsoid_boundary
from ccbook.sim.unicycle import error_rates

__all__ = ["umr_model", "pose_of_errors"]


def pose_of_errors(e, ref_pose) -> np.ndarray:
    """Invert (97): the poses (x, y, θ), shape (N, 3), with errors e (N, 3) from a reference pose (3,)."""
    e = np.atleast_2d(np.asarray(e, float))
    xd, yd, thd = ref_pose
    th = thd - e[:, 0]
    c, s = np.cos(th), np.sin(th)
    dx, dy = c * e[:, 1] - s * e[:, 2], s * e[:, 1] + c * e[:, 2]
    return np.column_stack([xd - dx, yd - dy, th])


def umr_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of the falsification harness for the chapter-7 cases (module notes)."""
    ref = case.reference(setting)
    ref0 = np.array(ref(0.0)[:3])
    u_max = np.array([setting["v_max"], setting["omega_max"]])
    R = np.zeros((7, 7))
    R[:3, :3] = design.matrices["R"]
    xw, yw = setting["x_wall"], setting["y_wall"]
    b = np.zeros((4, 7))
    b[0, 3], b[1, 3], b[2, 4], b[3, 4] = 1 / xw, -1 / xw, 1 / yw, -1 / yw
    s = design.scalars
    gain = UnitVectorGain(s["kappa"], s["f_max"], s["a_max"])
    mode = setting["controller"]
    K = case.printed["K"] if setting["gains"] == "printed" else design.matrices["K"]

    def law(runs, step):  # the unit-vector law has no integral state
        return BatchTrackingIsm(
            ref,
            K,
            design.matrices["A0"],
            u0max=design.matrices["u0max"],
            gain=gain,
            mode=mode,
            eps=setting["eps"],
        )

    def rhs(X, U, W, theta):
        sample = ref.sample(X[:, 6:7])  # (runs, 1): no unwrapping across runs
        v_d, om_d = sample["v"][:, 0], sample["omega"][:, 0]
        V = clip(U, u_max)
        v, om, d1, d2 = V[:, 0], V[:, 1], W[:, 0], W[:, 1]
        out = np.empty_like(X)
        out[:, :3] = error_rates(X[:, :3], (v, om), (d1, d2), v_d=v_d, omega_d=om_d)
        speed = (1.0 + d2) * v
        out[:, 3], out[:, 4], out[:, 5] = speed * np.cos(X[:, 5]), speed * np.sin(X[:, 5]), (1.0 + d1) * om
        out[:, 6] = 1.0
        return out

    def starts(rng, count):
        e = ellipsoid_boundary(design.matrices["R"], rng, count)
        return np.column_stack([e, pose_of_errors(e, ref0), np.zeros(count)])

    e0 = case.initial_error(setting)
    D = np.zeros((7, 2))
    D[0, 0], D[1, 1] = -design.scalars["omega_d_max"], -design.scalars["v_d_max"]
    return BatchModel(
        name=case.name,
        x0=np.concatenate([e0, np.asarray(setting["pose0"], float), [0.0]]),
        R=R,
        starts=starts,
        b=b,
        u_max=u_max,
        D=D,
        w_max=setting["d_max"],
        rhs=rhs,
        controller=law,
        dt=setting["dt"],
        t_final=setting["t_final"],
        setting=dict(setting),
    )
