"""The robot's own hypotheses of Theorem 3 (case ``umr-et``): what the chain's certificate adds on (119).

In order, after the lemmas' checks: ℰ(R) in the workspace (``workspace``), |e1| ≤ ē1 on ℰ(R) where the
LPV vertices hold (``e1_bound``), the τ limits within the wheels' (``wheel_limits``) and Lemma 3's region
within them (``sector_in_wheel_limits``), the saturated hold covered (``saturated_hold_covered``: the drift
δ̄ of the held σ(K e(t_k)) within Lemma 7's channel s·B, or no saturation on ℰ(R); it replaces Lemma 7's
``hold_unsaturated``), the vertex decrease of the valid (70a) (``vertex_decrease``), the exact check of h̄
(``sampled_check``), h̄ ≥ h_min and e(0) ∈ ℰ(R) − ℰ(R_s) (``x0_in_threshold_set``). See
:mod:`ccbook.methods.sampled._tracking` for the bounds they use.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi._record import Check
from ccbook.methods.sampled._theorem3_data import Certificate
from ccbook.methods.sampled._tracking import hold_drift, vertex_decrease
from ccbook.sim._unicycle_lpv import f_max

__all__ = ["certificate"]


def certificate(s, setting: Mapping[str, Any], u_max, out: Mapping[str, Any]) -> Certificate:
    """The robot's hypotheses after the lemmas' (module notes), its bounds and limits, e.g. τ̄, as scalars.

    Parameters
    ----------
    s : TrackingSetting
        The derived setting (:mod:`ccbook.methods.sampled._tracking_data`).
    setting : mapping
        The case parameters (e1_bar, d_max, omega_max, v_max, hold_scale, h_min).
    u_max : ndarray (2,)
        Lemma 7's τ limits (the printed ones in the thesis form).
    out : mapping
        The chain's pieces (:class:`ccbook.methods.sampled._theorem3_data.Theorem3Data`, ``certify``).
    """
    l7, l9, check, level = out["lemma7"], out["lemma9"], out["check"], out["x0_threshold_level"]
    X1, K, R = l7.matrices["X1"], l7.matrices["K"], l7.matrices["R"]
    verts = s.model.vertex_systems()
    reach = float(np.sqrt(np.linalg.eigvalsh(X1[1:, 1:])[-1]))
    decay = vertex_decrease(R, K, verts)
    hold = float(np.max(np.sqrt(np.einsum("ij,jk,ik->i", K, X1, K)) / u_max))
    rates = u_max + setting["d_max"] * np.array([setting["omega_max"], setting["v_max"]])
    drift = hold_drift(K, X1, verts, rates=rates, h_min=setting["h_min"])
    allowed = setting["hold_scale"] * s.model.w_max if l7.form == "valid" else 0.0
    covered = hold <= 1 + 1e-9 or float(np.linalg.norm(drift)) <= allowed
    G0 = l7.matrices["G0"]
    wheels = np.sqrt(np.einsum("ij,jk,ik->i", G0, X1, G0)) / s.limits
    h_bar = l9.scalars["h_bar"]
    checks = {
        "workspace": Check(
            "workspace",
            reach <= s.radius * (1 + 1e-9),
            reach / s.radius,
            "max ‖(e2, e3)‖ over ℰ(R) / r ≤ 1: the robot stays in the workspace box",
        ),
        "e1_bound": Check(
            "e1_bound",
            np.sqrt(X1[0, 0]) <= setting["e1_bar"] * (1 + 1e-9),
            float(np.sqrt(X1[0, 0])),
            "max |e1| over ℰ(R) ≤ ē1: sinc e1 > 0, where the LPV vertices hold",
        ),
        "wheel_limits": Check(
            "wheel_limits",
            bool(np.all(u_max <= s.limits * (1 + 1e-9))),
            float(np.max(u_max / s.limits)),
            "σ(τ) limits ≤ (ω_max − ω̄_d, v_max − v̄_d): the saturated law keeps |ω| ≤ ω_max, |v| ≤ v_max",
        ),
        "sector_in_wheel_limits": Check(
            "sector_in_wheel_limits",
            bool(np.all(wheels <= 1 + 1e-9)),
            float(np.max(wheels)),
            "max |G0_i e| over ℰ(R) within the wheel-safe τ limits (Lemma 3's region)",
        ),
        "saturated_hold_covered": Check(
            "saturated_hold_covered",
            covered,
            float(np.linalg.norm(drift) / max(allowed, 1e-300)),
            f"held σ(K e(t_k)) covered: ‖δ̄‖ ≤ s·w_max for Lemma 7's channel sB (value: the ratio), "
            f"or max_i |K_i e|/τ_i,max ≤ 1 on ℰ(R) (it is {hold:.3g})",
        ),
        "vertex_decrease": Check(
            "vertex_decrease",
            decay < 0,
            decay,
            "max_j λ_max(He{R(A_j + BK)}) in the R-metric < 0 at every vertex (valid (70a), φ = w = 0)",
        ),
        "sampled_check": Check(
            "sampled_check",
            check["passed"],
            check["worst"],
            "ρ(Φ_j(h)) < 1 at every vertex around ℰ(P) for h ≤ h̄ (exact discretisation)",
        ),
        "h_bar_above_h_min": Check(
            "h_bar_above_h_min",
            h_bar >= setting["h_min"],
            h_bar,
            "h̄ ≥ h_min: the periodic law respects the minimum inter-update time",
        ),
        "x0_in_threshold_set": Check(
            "x0_in_threshold_set",
            level <= 1.0 + 1e-9,
            level,
            "e(0) ∈ ℰ(R) − ℰ(R_s): a hold of h_min from e(0) stays in ℰ(R)",
        ),
    }
    b = s.bounds
    scalars = {
        "workspace_radius": s.radius,
        "A_max": s.model.a_max(),
        "F_max": f_max(setting["d_max"], setting["v_max"], setting["omega_max"], form="thesis"),
        "omega_d_bar": b["omega_max"],
        "v_d_min": b["v_min"],
        "v_d_max": b["v_max"],
        "tau1_max": u_max[0],
        "tau2_max": u_max[1],
    }
    return Certificate(checks, scalars, {"vertices": s.model.vertices, "A0": s.model.A0}, {"setting": s})
