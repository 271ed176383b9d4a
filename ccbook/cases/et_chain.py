"""The chain of chapter-5 designs of case ``et-example``: Lemma 7 → Lemma 8 → Lemma 9 → threshold.

Lemma 7 gives K, ℰ(R) and ℰ(P); Lemma 8 checks the hold h_min with (77); Lemma 9 by Algorithm 5.2
gives h̄, K2 and ℰ(P_c); then the threshold ε of the forced hold and the independent exact check of h̄
(:mod:`ccbook.methods.sampled.zoh`). :func:`chain` returns every piece by name and their union as one
:class:`Design` whose checks name the lemma each came from.

Theorem 3's own hypotheses are checks too: ``x0_in_threshold_set`` (x(0) ∈ ℰ(R) − ℰ(R_s), value
the largest yᵀRy over the ball of radius ε around x(0), ≤ 1) and ``hold_unsaturated`` (Lemma 8
analyses u = Kx(t_k); the applied σ(Kx(t_k)) equals it when |Kx| ≤ u_max on ℰ(R)). In the valid form
the chain can impose both in Lemma 7: ``input_bound`` adds the LMI |Kx| ≤ u_max on ℰ(R), and up to
``threshold_rounds`` re-solves require the ball of radius ε(X1) (1.05 times the last ε) around x(0)
inside ℰ(R), stopping when ε of the new ℰ(R) fits; the last feasible solve is kept, and the check says
whether it fits. A printed-form chain is judged by the valid conditions: the valid (70a) at its
point (on the LPV box around its ℰ(R)), the valid Lemma 8 at its K and R, and the valid ε.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign
from ccbook.lmi.program import recheck
from ccbook.lmi.record import Check, Design
from ccbook.methods.sampled.lemma7 import Lemma7Design
from ccbook.methods.sampled.period import Lemma8Check, Lemma9Design
from ccbook.methods.sampled.trigger import erosion_boundary, excursion_radius, thesis_epsilon, threshold_level
from ccbook.methods.sampled.zoh import sampled_check
from ccbook.sim.plants import EtExamplePlant, et_example_lpv

__all__ = ["ChainPlant", "SECTION54", "compile_lemmas", "lemma7_at", "lemma9_at", "chain"]


@dataclass(frozen=True)
class ChainPlant:
    """The plant data of the chain: ẋ = (A0 + Σ α_j A_j) x + B u + D w, its LPV box model and a name.

    ``lpv(box)`` returns an object with ``vertex_systems()`` (the matrices the decrease LMIs are
    imposed at, ``count`` of them) valid on the box |x_i| ≤ box_i.
    """

    A0: np.ndarray
    B: np.ndarray
    D: np.ndarray
    lpv: Callable
    count: int
    name: str


SECTION54 = ChainPlant(EtExamplePlant.A0, EtExamplePlant.B, EtExamplePlant.D, et_example_lpv, 4, "et-example")


def compile_lemmas(form: str, x_bar, input_bound: bool = False, plant: ChainPlant = SECTION54) -> dict:
    """The Lemma 7, 8 and 9 problems of a form and state box, compiled (keys ``lemma7/8/9``, ``plant``)."""
    count = plant.count if form == "valid" else 1
    bound = input_bound and form == "valid"
    B, D = plant.B, plant.D
    return {
        "lemma7": Lemma7Design(
            plant.A0, B, D, polytope=Polytope.box(x_bar), vertices=count, form=form, input_bound=bound
        ),
        "lemma8": Lemma8Check(B, D, count, form=form),
        "lemma9": Lemma9Design(B, D, count, form=form),
        "plant": plant,
    }


def lemma7_at(
    design: Lemma7Design, verts, p: Mapping[str, Any], box, *, solver="CLARABEL", ball=0.0
) -> Design:
    """Lemma 7 (70) at the case parameters ``p`` on the box |x_i| ≤ box_i (x(0) ball (70f) if ``ball``)."""
    opts = {k: p[k] for k in ("gamma", "delta", "p_ratio")} | ({"x0_ball": ball} if ball else {})
    return design.solve(verts, p["u_max"], p["w_max"], x_bar=box, x0=p["x0"], solver=solver, **opts)


def lemma9_at(design: Lemma9Design, verts, X2, p: Mapping[str, Any], *, solver="CLARABEL") -> Design:
    """Lemma 9 (80) by Algorithm 5.2 (the bisection of h̄) at the case parameters ``p``, inside ℰ(X2⁻¹)."""
    opts = {k: p[k] for k in ("h_max", "kappa2", "gamma3", "epsilon", "w_max", "u_max", "tol")}
    return design.solve(verts, X2, p["h_min"], solver=solver, **opts)


def _lemma7(objects, verts, model, *, p, box, form, solver):
    """Lemma 7, then (valid form) up to ``threshold_rounds`` re-solves with the x(0) ball (module notes).

    The ball variant is compiled on first use and kept in ``objects`` (key ``"lemma7 ball"``).
    """
    obj = objects["lemma7"]

    def solve(ball):
        return lemma7_at(obj if ball == 0.0 else ball_design, verts, p, box, solver=solver, ball=ball)

    l7 = solve(0.0)
    if form != "valid" or not p.get("threshold_rounds"):
        return l7
    if "lemma7 ball" not in objects:
        objects["lemma7 ball"] = Lemma7Design(
            obj.A0,
            obj.B,
            obj.D,
            polytope=obj.polytope,
            vertices=obj.count,
            form=obj.form,
            input_bound=obj.input_bound,
            x0_ball=True,
        )
    ball_design = objects["lemma7 ball"]
    B, D = obj.B, obj.D
    for _ in range(int(p.get("threshold_rounds", 0))):
        eps = excursion_radius(
            model.vertex_systems(),
            l7.matrices["X1"],
            B,
            D=D,
            u_max=p["u_max"],
            w_max=p["w_max"],
            h_min=p["h_min"],
        )
        if eps <= l7.params["x0_ball"]:
            break
        try:
            l7 = solve(1.05 * eps)
        except InfeasibleDesign:
            break
    return l7


def chain(
    objects: dict,
    p: Mapping[str, Any],
    form: str,
    solver: str = "CLARABEL",
    *,
    valid_objects: Mapping[str, Any] | None = None,
) -> dict:
    """Solve the chain with the compiled ``objects`` at the case parameters ``p``; every piece, by name.

    ``valid_objects`` (the valid form's compiled lemmas) judge a printed-form chain by the valid
    conditions; without them a printed-form chain cannot be certified.
    """
    pl = objects["plant"]
    A0, B, D, n = pl.A0, pl.B, pl.D, pl.A0.shape[0]
    x_bar = np.asarray(p["x_bar"], dtype=float)
    box = p["lpv_scale"] * x_bar if form == "valid" else x_bar
    model = pl.lpv(box)
    verts = model.vertex_systems() if form == "valid" else [A0 + p["shift"] * np.eye(n)]
    l7 = _lemma7(objects, verts, model, p=p, box=box, form=form, solver=solver)
    K, R, X1, X2 = (l7.matrices[k] for k in ("K", "R", "X1", "X2"))
    l8 = objects["lemma8"].solve(
        verts, K, R, h_min=p["h_min"], kappa1=p["kappa1"], gamma2=p["gamma2"], w_max=p["w_max"], solver=solver
    )
    model_p = pl.lpv(np.sqrt(np.diag(X2)))
    verts9 = model_p.vertex_systems() if form == "valid" else verts
    l9 = lemma9_at(objects["lemma9"], verts9, X2, p, solver=solver)
    check = sampled_check(model_p.vertex_systems(), B, l9.matrices["K2"], h_bar=l9.scalars["h_bar"])
    if form == "valid":
        eps = excursion_radius(
            model.vertex_systems(), X1, B, D=D, u_max=p["u_max"], w_max=p["w_max"], h_min=p["h_min"]
        )
        radius, Rs = eps, np.eye(n) / eps**2
    else:
        eps = thesis_epsilon(A0, p["shift"], K, R=R, D=D, w_max=p["w_max"], h_min=p["h_min"])["epsilon"]
        radius, Rs = np.sqrt(eps), np.eye(n) / eps
    edge = erosion_boundary(R, radius)
    x0_level = threshold_level(R, radius, p["x0"])
    design = _combine(form, p, l7, l8, l9, check, eps, Rs, edge, x0_level, solver, pl.name)
    extra = {
        "x0_in_threshold_set": Check(
            "x0_in_threshold_set",
            x0_level <= 1.0,
            x0_level,
            "max of yᵀRy over the ball of radius ε around x(0) ≤ 1: x(0) ∈ ℰ(R) − ℰ(R_s) (Theorem 3)",
        )
    }
    if form != "valid":
        extra.update(_valid_at_point(valid_objects, l7, p, solver))
    design = replace(design, checks={**design.checks, **extra})
    out = {"design": design, "lemma7": l7, "lemma8": l8, "lemma9": l9, "check": check, "radius": radius}
    out.update(edge=edge, x0_threshold_level=x0_level, model=model, model_P=model_p)
    return out


def _combine(form, p, l7, l8, l9, check, eps, Rs, edge, x0_level, solver, name) -> Design:
    margins = {f"{d.name} {k}": m for d in (l7, l8, l9) for k, m in d.margins.items()}
    checks = dict(l7.checks)
    for lemma in (l8, l9):
        checks.update(
            {f"{lemma.name} {k}": replace(c, name=f"{lemma.name} {k}") for k, c in lemma.checks.items()}
        )
    checks["sampled_check"] = Check(
        "sampled_check",
        check["passed"],
        check["worst"],
        "ρ(Φ_j(h)) < 1 at every vertex of the box around ℰ(P) for h ≤ h̄ (exact discretisation)",
    )
    checks["threshold_set_nonempty"] = Check(
        "threshold_set_nonempty", len(edge) > 0, float(len(edge)), "ℰ(R) − ℰ(R_s) is not empty"
    )
    mats = dict(l7.matrices)
    mats.update({k: l9.matrices[k] for k in ("K2", "P1", "P2", "P_c")})
    mats["R_s"] = Rs
    scalars = {
        "h_bar": l9.scalars["h_bar"],
        "lemma9_tests": l9.scalars["tests"],
        "lemma9_t": l9.scalars["t"],
        "lemma8_t": l8.scalars["t"],
        "varepsilon": eps,
        "worst_rho": check["worst"],
        "x0_threshold_level": x0_level,
        "volume": l7.scalars["volume"],
    }
    return Design(
        name=name,
        form=form,
        matrices=mats,
        scalars=scalars,
        solver=solver,
        status=l9.status,
        solve_time=l7.solve_time + l8.solve_time + l9.solve_time,
        margins=margins,
        checks=checks,
        params={k: p[k] for k in ("h_min", "u_max", "w_max", "rho", "kappa1", "gamma2", "kappa2", "gamma3")},
    )


def _valid_at_point(valid, l7, p, solver) -> dict[str, Check]:
    """A printed-form chain judged by the valid conditions (module notes)."""
    B, D = SECTION54.B, SECTION54.D
    X1, K, R = l7.matrices["X1"], l7.matrices["K"], l7.matrices["R"]
    if valid is None:
        return {"valid form": Check("valid form", False, None, "not re-checked against the valid conditions")}
    reach = np.sqrt(np.diag(X1))
    inside = bool(np.all(reach <= np.asarray(p["x_bar"], dtype=float)))
    verts = et_example_lpv(np.minimum(reach, p["x_bar"])).vertex_systems()
    lmi7 = valid["lemma7"]
    point = {"X1": X1, "Y": l7.matrices["Y"], "Z": l7.matrices["G0"] @ X1, "M": None}
    n = X1.shape[0]
    gamma = p["gamma"]
    point["M"] = gamma * X1 @ np.linalg.inv(l7.matrices["X2"]) @ X1 + 1e-9 * np.eye(n)
    vals = {f"A{j}": A for j, A in enumerate(verts)}
    vals.update(delta=np.atleast_1d(p["delta"]) * np.ones(1), gq=gamma / p["w_max"] ** 2)
    decrease = [lmi for lmi in lmi7.lmis if lmi.name.startswith("(70a)")]
    worst = max(m.max_eig - m.bound for m in recheck(decrease, {**point, **vals}, 1e-6).values())
    out = {
        "valid (70a) at the printed-form point": Check(
            "valid (70a) at the printed-form point",
            inside and worst <= 0.0,
            worst,
            "λ_max + margin/2 of the valid (70a) (D, one LMI per vertex of the LPV box around ℰ(R)) ≤ 0",
        )
    }
    l8 = valid["lemma8"].solve(
        verts, K, R, h_min=p["h_min"], kappa1=p["kappa1"], gamma2=p["gamma2"], w_max=p["w_max"], solver=solver
    )
    out["valid Lemma 8 (72) at the printed-form point"] = Check(
        "valid Lemma 8 (72) at the printed-form point",
        l8.checks["(72)"].passed,
        l8.checks["(72)"].value,
        "the valid (72) (non-symmetric P2, P3, S12) holds at the printed K, R with a margin t > 0",
    )
    eps = excursion_radius(verts, X1, B, D=D, u_max=p["u_max"], w_max=p["w_max"], h_min=p["h_min"])
    level = threshold_level(R, eps, p["x0"])
    out["valid x0_in_threshold_set"] = Check(
        "valid x0_in_threshold_set",
        level <= 1.0,
        level,
        "x(0) ∈ ℰ(R) − ℰ(R_s) with the rigorous ε (Grönwall) instead of the printed (74)",
    )
    out["valid Lemma 9"] = Check(
        "valid Lemma 9",
        False,
        None,
        "the printed (79) is not re-checked in the valid form (it certifies unstable loops, notebook 05)",
    )
    return out
