"""The chain of chapter-5 designs of case ``et-example``: Lemma 7 → Lemma 8 → Lemma 9 → threshold.

Lemma 7 gives K, ℰ(R) and ℰ(P); Lemma 8 checks the hold h_min with (77); Lemma 9 by Algorithm 5.2
gives h̄, K2 and ℰ(P_c); then the threshold ε of the forced hold and the independent exact check of h̄
(:mod:`ccbook.methods.sampled.zoh`). :func:`chain` returns every piece by name and their union as one
:class:`Design` whose checks name the lemma each came from.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from ccbook.core.sets import Polytope
from ccbook.lmi.record import Check, Design
from ccbook.methods.sampled.lemma7 import Lemma7Design
from ccbook.methods.sampled.period import Lemma8Check, Lemma9Design
from ccbook.methods.sampled.trigger import erosion_boundary, excursion_radius, thesis_epsilon, threshold_level
from ccbook.methods.sampled.zoh import sampled_check
from ccbook.sim.plants import EtExamplePlant, et_example_lpv

__all__ = ["compile_lemmas", "chain"]

B, D, A0 = EtExamplePlant.B, EtExamplePlant.D, EtExamplePlant.A0


def compile_lemmas(form: str, x_bar) -> dict:
    """The Lemma 7, 8 and 9 problems of a form and state box, compiled (keys ``lemma7/8/9``)."""
    count = 4 if form == "valid" else 1
    return {
        "lemma7": Lemma7Design(A0, B, D, polytope=Polytope.box(x_bar), vertices=count, form=form),
        "lemma8": Lemma8Check(B, D, count, form=form),
        "lemma9": Lemma9Design(B, D, count, form=form),
    }


def chain(objects: Mapping[str, Any], p: Mapping[str, Any], form: str, solver: str = "CLARABEL") -> dict:
    """Solve the chain with the compiled ``objects`` at the case parameters ``p``; every piece, by name."""
    x_bar = np.asarray(p["x_bar"], dtype=float)
    box = p["lpv_scale"] * x_bar if form == "valid" else x_bar
    model = et_example_lpv(box)
    verts = model.vertex_systems() if form == "valid" else [A0 + p["shift"] * np.eye(2)]
    l7 = objects["lemma7"].solve(
        verts,
        p["u_max"],
        p["w_max"],
        gamma=p["gamma"],
        delta=p["delta"],
        p_ratio=p["p_ratio"],
        x_bar=box,
        x0=p["x0"],
        solver=solver,
    )
    K, R, X1, X2 = (l7.matrices[k] for k in ("K", "R", "X1", "X2"))
    l8 = objects["lemma8"].solve(
        verts, K, R, h_min=p["h_min"], kappa1=p["kappa1"], gamma2=p["gamma2"], w_max=p["w_max"], solver=solver
    )
    model_p = et_example_lpv(np.sqrt(np.diag(X2)))
    verts9 = model_p.vertex_systems() if form == "valid" else verts
    l9 = objects["lemma9"].solve(
        verts9,
        X2,
        p["h_min"],
        h_max=p["h_max"],
        kappa2=p["kappa2"],
        gamma3=p["gamma3"],
        epsilon=p["epsilon"],
        w_max=p["w_max"],
        u_max=p["u_max"],
        tol=p["tol"],
        solver=solver,
    )
    check = sampled_check(model_p.vertex_systems(), B, l9.matrices["K2"], h_bar=l9.scalars["h_bar"])
    if form == "valid":
        eps = excursion_radius(
            model.vertex_systems(), X1, B, D=D, u_max=p["u_max"], w_max=p["w_max"], h_min=p["h_min"]
        )
        radius, Rs = eps, np.eye(2) / eps**2
    else:
        eps = thesis_epsilon(A0, p["shift"], K, R=R, D=D, w_max=p["w_max"], h_min=p["h_min"])["epsilon"]
        radius, Rs = np.sqrt(eps), np.eye(2) / eps
    edge = erosion_boundary(R, radius)
    x0_level = threshold_level(R, radius, p["x0"])
    design = _combine(form, p, l7, l8, l9, check, eps, Rs, edge, x0_level, solver)
    out = {"design": design, "lemma7": l7, "lemma8": l8, "lemma9": l9, "check": check, "radius": radius}
    out.update(edge=edge, x0_threshold_level=x0_level, model=model, model_P=model_p)
    return out


def _combine(form, p, l7, l8, l9, check, eps, Rs, edge, x0_level, solver) -> Design:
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
        name="et-example",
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
