"""The chain of chapter-5 designs applied to the unicycle's error dynamics (119): case ``umr-et``.

Reference bounds → LPV vertices, D, τ limits and workspace faces (:mod:`ccbook.methods.sampled.tracking`)
→ Lemma 7 (K, ℰ(R), ℰ(P)) → Lemma 8 (the hold h_min, with (77)) → Lemma 9 by Algorithm 5.2 (h̄, K2,
ℰ(P_c)) → the threshold ε of the forced hold and the exact-discretisation check of h̄. :func:`chain`
returns every piece by name and their union as one :class:`Design`, whose checks name the lemma each
came from. The thesis form (``form="thesis"``) uses the printed A0 (117a) with the shift A0 + A_max I,
X1·D in (70a), the printed τ limits, the faces |e2|, |e3| ≤ xy-bar of (102) and the printed (72),
(79); it is judged by the same valid checks.

Lemma 8 and Lemma 9 both start from Lemma 7's result and not from each other, so :func:`chain` solves
them at once (:func:`ccbook.lmi.parallel.beside`; the results are those of solving one after the
other). Lemma 9's Algorithm 5.2 searches the fixed grid h_min + k·tol
(:mod:`ccbook.methods.sampled.grid_search`): cold by default (``python -m ccbook design``), or from a
previous h̄ (``start``, what the Explore panel passes) in about two solves when h̄ moves little; both
return a certified h̄ whose grid neighbour h̄ + tol fails, the same one whenever the feasible periods
form an interval.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from ccbook.core.sets import Polytope
from ccbook.lmi.parallel import beside
from ccbook.lmi.record import Check, Design
from ccbook.methods.sampled.lemma7 import Lemma7Design
from ccbook.methods.sampled.period import Lemma8Check, Lemma9Design
from ccbook.methods.sampled.tracking import (
    E1,
    B,
    disc_faces,
    hold_drift,
    tracking_model,
    vertex_decrease,
    virtual_limits,
    workspace_radius,
)
from ccbook.methods.sampled.trigger import excursion_radius, thesis_epsilon, threshold_level
from ccbook.methods.sampled.zoh import sampled_check
from ccbook.sim.unicycle import Lemniscate, tracking_errors
from ccbook.sim.unicycle_lpv import f_max
from ccbook.thesis import ch8

__all__ = ["compile_lemmas", "setting", "chain"]

#: Sides of the polygon that stands for the workspace disc in (70e).
SIDES = 8


def compile_lemmas(
    form: str, D, polytope: Polytope, *, input_bound: bool = True, hold_scale: float = 8.0
) -> dict:
    """The Lemma 7, 8 and 9 problems of a form, D and workspace polytope, compiled (keys ``lemma7/8/9``).

    D and the faces are constants of the compiled LMIs, so a new (ω_max, v_max) or workspace compiles
    again (the case keeps one set per key). ``input_bound`` adds Lemma 9's LMI |K2 e| ≤ τ_max on ℰ(P)
    (the exact check is made either way). The valid Lemma 7 carries the extra channel ``hold_scale``·B of
    the saturated hold (:mod:`ccbook.methods.sampled.tracking`).
    """
    count = 4 if form == "valid" else 1
    A0 = E1 if form == "valid" else np.array(ch8.A0)  # used for Assumption 7; vertices come at solve
    return {
        "lemma7": Lemma7Design(
            A0,
            B,
            np.hstack([D, hold_scale * B]) if form == "valid" else D,
            polytope=polytope,
            vertices=count,
            form=form,
        ),
        "lemma8": Lemma8Check(B, D, count, form=form),
        "lemma9": Lemma9Design(B, D, count, form=form, input_bound=input_bound),
    }


def setting(p: Mapping[str, Any], form: str) -> dict:
    """Everything the LMIs need, derived from the case parameters (raises InvalidInput when inconsistent)."""
    ref = Lemniscate(p["omega0"])
    bounds = ref.bounds(p["t_final"])
    x_rng, y_rng = (-p["x_max"], p["x_max"]), (-p["y_max"], p["y_max"])
    radius = workspace_radius(bounds["x"], bounds["y"], x_range=x_rng, y_range=y_rng)
    lim = virtual_limits(p["v_max"], p["omega_max"], v_d_max=bounds["v_max"], omega_d_max=bounds["omega_max"])
    model = tracking_model(
        (bounds["v_min"], bounds["v_max"]), p["e1_bar"], p["omega_max"], v_max=p["v_max"], d_max=p["d_max"]
    )
    e0 = tracking_errors(np.asarray(p["pose0"]), ref.pose(np.array([0.0]))[0])
    out = {"reference": ref, "bounds": bounds, "radius": radius, "limits": lim, "model": model, "e0": e0}
    if form == "valid":
        out["polytope"] = disc_faces(radius, SIDES)
        out["vertices"] = model.vertex_systems()
        out["u_max"] = lim
        out["box"] = np.array([p["e1_bar"], radius, radius])
    else:
        xy = (x_rng[1] - x_rng[0]) + (y_rng[1] - y_rng[0])
        out["polytope"] = Polytope(np.array([[0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]) / xy)
        out["vertices"] = [np.array(ch8.A0) + p["shift"] * np.eye(3)]
        out["u_max"] = np.array([bounds["omega_max"] + p["omega_max"], bounds["v_max"] + p["v_max"]])
        out["box"] = np.array([p["e1_bar"], xy, xy])
    return out


def chain(
    objects: Mapping[str, Any], p: Mapping[str, Any], form: str, solver: str = "CLARABEL", *, start=None
) -> dict:
    """Solve the chain with the compiled ``objects`` (see compile_lemmas) at ``p``; every piece by name.

    ``start`` (a previous h̄, or ``None``: cold) is where Lemma 9's grid search begins (module notes).
    """
    s = setting(p, form)
    model, D, w_max = s["model"], s["model"].D, s["model"].w_max
    w7 = np.sqrt(2.0) * w_max if form == "valid" else w_max  # ‖(w, δ/s)‖ ≤ √2 w_max
    l7 = objects["lemma7"].solve(
        s["vertices"], s["u_max"], w7, gamma=p["gamma"], delta=p["delta"], p_ratio=p["p_ratio"],
        x_bar=s["box"], x0=s["e0"], solver=solver,
    )  # fmt: skip
    K, R, X1, X2 = (l7.matrices[k] for k in ("K", "R", "X1", "X2"))
    e1_p = min(p["e1_bar"], float(np.sqrt(X2[0, 0])) * (1 + 1e-6))
    b = s["bounds"]
    model_p = tracking_model(
        (b["v_min"], b["v_max"]), e1_p, p["omega_max"], v_max=p["v_max"], d_max=p["d_max"]
    )
    verts9 = model_p.vertex_systems() if form == "valid" else s["vertices"]
    l8, l9 = beside(
        lambda: _lemma8(objects["lemma8"], s["vertices"], K, R=R, p=p, w_max=w_max, solver=solver),
        lambda: objects["lemma9"].solve(
            verts9, X2, p["h_min"], h_max=p["h_max"], kappa2=p["kappa2"], gamma3=p["gamma3"],
            epsilon=p["epsilon"], w_max=w_max, u_max=s["limits"], tol=p["tol"], split="grid",
            start=start, solver=solver,
        ),
    )  # fmt: skip
    check = sampled_check(model_p.vertex_systems(), B, l9.matrices["K2"], h_bar=l9.scalars["h_bar"])
    if form == "valid":
        eps = excursion_radius(
            model.vertex_systems(), X1, B, D=D, u_max=s["limits"], w_max=w_max, h_min=p["h_min"]
        )
        radius, Rs = eps, np.eye(3) / eps**2
    else:
        eps = thesis_epsilon(np.array(ch8.A0), p["shift"], K, R=R, D=D, w_max=w_max, h_min=p["h_min"])
        eps = eps["epsilon"]
        radius, Rs = np.sqrt(eps), np.eye(3) / eps
    level = threshold_level(R, radius, s["e0"])
    design = _combine(form, p, s, (l7, l8, l9), check=check, eps=eps, Rs=Rs, level=level, solver=solver)
    out = {"design": design, "lemma7": l7, "lemma8": l8, "lemma9": l9, "check": check, "radius": radius}
    out.update(setting=s, model_P=model_p, x0_threshold_level=level)
    return out


def _lemma8(check, vertices, K, *, R, p, w_max, solver) -> Design:
    """Lemma 8 solved on R/λ_max(R), γ2/λ_max(R): (72) is homogeneous in (R, P2, P3, S1, R1, S12, γ2).

    The scaling only conditions the numbers (ℰ(R) of the robot is small, R large); (77) is judged
    with the true γ2.
    """
    scale = float(np.linalg.eigvalsh(R)[-1])
    out = check.solve(
        vertices, K, R / scale, h_min=p["h_min"], kappa1=p["kappa1"], gamma2=p["gamma2"] / scale,
        w_max=w_max, solver=solver,
    )  # fmt: skip
    ratio = p["gamma2"] * w_max**2 / (2 * p["kappa1"])
    checks = dict(out.checks)
    checks["(77)"] = Check("(77)", ratio <= 1.0, ratio, "γ2 w_max² / (2κ1) ≤ 1: ℰ(R̃_c) ⊂ ℰ(R)")
    return replace(out, checks=checks, params=dict(out.params, gamma2=p["gamma2"], scale=scale))


def _combine(form, p, s, lemmas, *, check, eps, Rs, level, solver) -> Design:
    l7, l8, l9 = lemmas
    margins = {f"{d.name} {k}": m for d in (l7, l8, l9) for k, m in d.margins.items()}
    checks = dict(l7.checks)
    checks.pop("hold_unsaturated", None)  # one of the two ways "saturated_hold_covered" accepts
    for lemma in (l8, l9):
        checks.update(
            {f"{lemma.name} {k}": replace(c, name=f"{lemma.name} {k}") for k, c in lemma.checks.items()}
        )
    X1 = l7.matrices["X1"]
    reach = float(np.sqrt(np.linalg.eigvalsh(X1[1:, 1:])[-1]))
    decay = vertex_decrease(l7.matrices["R"], l7.matrices["K"], s["model"].vertex_systems())
    K = l7.matrices["K"]
    hold = float(np.max(np.sqrt(np.einsum("ij,jk,ik->i", K, X1, K)) / s["u_max"]))
    rates = s["u_max"] + p["d_max"] * np.array([p["omega_max"], p["v_max"]])
    drift = hold_drift(K, X1, s["model"].vertex_systems(), rates=rates, h_min=p["h_min"])
    allowed = p["hold_scale"] * s["model"].w_max if form == "valid" else 0.0
    covered = hold <= 1 + 1e-9 or float(np.linalg.norm(drift)) <= allowed
    wheels = np.sqrt(np.einsum("ij,jk,ik->i", l7.matrices["G0"], X1, l7.matrices["G0"])) / s["limits"]
    checks.update(
        {
            "workspace": Check(
                "workspace", reach <= s["radius"] * (1 + 1e-9), reach / s["radius"],
                "max ‖(e2, e3)‖ over ℰ(R) / r ≤ 1: the robot stays in the workspace box",
            ),
            "e1_bound": Check(
                "e1_bound", np.sqrt(X1[0, 0]) <= p["e1_bar"] * (1 + 1e-9), float(np.sqrt(X1[0, 0])),
                "max |e1| over ℰ(R) ≤ ē1: sinc e1 > 0, where the LPV vertices hold",
            ),
            "wheel_limits": Check(
                "wheel_limits", bool(np.all(s["u_max"] <= s["limits"] * (1 + 1e-9))),
                float(np.max(s["u_max"] / s["limits"])),
                "σ(τ) limits ≤ (ω_max − ω̄_d, v_max − v̄_d): the saturated law keeps |ω| ≤ ω_max, |v| ≤ v_max",
            ),
            "sector_in_wheel_limits": Check(
                "sector_in_wheel_limits", bool(np.all(wheels <= 1 + 1e-9)), float(np.max(wheels)),
                "max |G0_i e| over ℰ(R) within the wheel-safe τ limits (Lemma 3's region)",
            ),
            "saturated_hold_covered": Check(
                "saturated_hold_covered", covered, float(np.linalg.norm(drift) / max(allowed, 1e-300)),
                f"held σ(K e(t_k)) covered: ‖δ̄‖ ≤ s·w_max for Lemma 7's channel sB (value: the ratio), "
                f"or max_i |K_i e|/τ_i,max ≤ 1 on ℰ(R) (it is {hold:.3g})",
            ),
            "vertex_decrease": Check(
                "vertex_decrease", decay < 0, decay,
                "max_j λ_max(He{R(A_j + BK)}) in the R-metric < 0 at every vertex (valid (70a), φ = w = 0)",
            ),
            "sampled_check": Check(
                "sampled_check", check["passed"], check["worst"],
                "ρ(Φ_j(h)) < 1 at every vertex around ℰ(P) for h ≤ h̄ (exact discretisation)",
            ),
            "h_bar_above_h_min": Check(
                "h_bar_above_h_min", l9.scalars["h_bar"] >= p["h_min"], l9.scalars["h_bar"],
                "h̄ ≥ h_min: the periodic law respects the minimum inter-update time",
            ),
            "x0_in_threshold_set": Check(
                "x0_in_threshold_set", level <= 1.0 + 1e-9, level,
                "e(0) ∈ ℰ(R) − ℰ(R_s): a hold of h_min from e(0) stays in ℰ(R)",
            ),
        }
    )  # fmt: skip
    mats = dict(l7.matrices)
    mats.update({k: l9.matrices[k] for k in ("K2", "P1", "P2", "P_c")})
    mats.update(R_s=Rs, vertices=s["model"].vertices, A0=s["model"].A0)
    b = s["bounds"]
    scalars = {
        "h_bar": l9.scalars["h_bar"], "lemma9_tests": l9.scalars["tests"], "lemma9_t": l9.scalars["t"],
        "lemma9_h_fail": l9.scalars["h_fail"], "lemma9_start": l9.scalars["start"],
        "lemma8_t": l8.scalars["t"], "varepsilon": eps, "worst_rho": check["worst"],
        "x0_threshold_level": level, "workspace_radius": s["radius"], "A_max": s["model"].a_max(),
        "F_max": f_max(p["d_max"], p["v_max"], p["omega_max"], form="thesis"), "omega_d_bar": b["omega_max"],
        "v_d_min": b["v_min"], "v_d_max": b["v_max"], "tau1_max": s["u_max"][0], "tau2_max": s["u_max"][1],
    }  # fmt: skip
    keys = ("h_min", "omega0", "v_max", "omega_max", "d_max", "rho", "kappa1", "gamma2", "kappa2", "gamma3")
    return Design(
        name="umr-et", form=form, matrices=mats, scalars=scalars, solver=solver, status=l9.status,
        solve_time=l7.solve_time + l8.solve_time + l9.solve_time, margins=margins, checks=checks,
        params={k: p[k] for k in keys},
    )  # fmt: skip


def lemma8_bound(objects, result: Mapping[str, Any], p: Mapping[str, Any], *, h_hi: float, tol: float):
    """The largest hold h ∈ [h_min, h_hi] for which Lemma 8's (72) holds with K, R of ``result``.

    Algorithm 5.2's bracket search (:func:`ccbook.methods.sampled.krasovskii.largest_feasible`) on (72);
    h_min is certified for the event-triggered part exactly when h_min ≤ this bound. Returns
    ``(h, tests)``.
    """
    from ccbook.methods.sampled.krasovskii import largest_feasible

    d, s = result["design"], result["setting"]
    check = objects["lemma8"]
    K, R, w_max = d.matrices["K"], d.matrices["R"], s["model"].w_max
    scale = float(np.linalg.eigvalsh(R)[-1])

    def test(h):
        out = check.solve(
            s["vertices"], K, R / scale, h_min=h, kappa1=p["kappa1"], gamma2=p["gamma2"] / scale, w_max=w_max
        )
        return out.scalars["t"], (out if out.checks["(72)"].passed else None)

    h, _, tests = largest_feasible(test, p["h_min"], h_hi, tol=tol)
    return h, tests
