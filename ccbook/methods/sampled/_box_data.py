"""A chapter-5 plant on a state box as Theorem 3's data: section 5.4's example, or your own linear plant.

The plant is ẋ = (A0 + Σ α_j A_j) x + B u + D w (67) with |x_i| < x̄_i (65) (:class:`ChainPlant`). The
valid form imposes the decrease at the vertices of the LPV description on the box lpv_scale·x̄ that ℰ(R)
must fit in, and Lemma 9 on the box around ℰ(P); the thesis form at A0 + A_max I.

Theorem 3's own hypotheses are checks (the plant's certificate): the exact check of h̄, ℰ(R) − ℰ(R_s) not
empty (in the plane), ``x0_in_threshold_set`` (x(0) ∈ ℰ(R) − ℰ(R_s), value the largest yᵀRy over the ball
of radius ε around x(0), ≤ 1), and Lemma 7's ``hold_unsaturated`` (Lemma 8 analyses u = Kx(t_k); the
applied σ(Kx(t_k)) equals it when |Kx| ≤ u_max on ℰ(R)). In the valid form the chain can impose both in
Lemma 7: ``input_bound`` adds the LMI |Kx| ≤ u_max on ℰ(R), and ``threshold_rounds`` re-solves require the
ball around x(0) inside ℰ(R) (:mod:`ccbook.methods.sampled._theorem3`). A printed-form chain is judged by
the valid conditions: the valid (70a) at its point (on the LPV box around its ℰ(R)), the valid Lemma 8 at
its K and R, and the valid ε.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from ccbook.core.sets import Polytope
from ccbook.lmi._program import recheck
from ccbook.lmi._record import Check
from ccbook.methods.sampled._theorem3 import Theorem3Problem
from ccbook.methods.sampled._theorem3_data import Certificate, Theorem3Data
from ccbook.methods.sampled._trigger import erosion_boundary, excursion_radius, threshold_level
from ccbook.sim.plants import EtExamplePlant, et_example_lpv

__all__ = ["ChainPlant", "SECTION54", "box_problem", "box_data"]

#: The setting a design of this plant records.
PARAMS = ("h_min", "u_max", "w_max", "rho", "kappa1", "gamma2", "kappa2", "gamma3")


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


def box_problem(plant: ChainPlant, form: str, x_bar, input_bound: bool = False) -> Theorem3Problem:
    """Theorem 3's chain of a form and state box, compiled (``input_bound``: |Kx| ≤ u_max, valid form)."""
    count = plant.count if form == "valid" else 1
    bound = input_bound and form == "valid"
    return Theorem3Problem(
        plant.A0,
        plant.B,
        plant.D,
        polytope=Polytope.box(x_bar),
        vertices=count,
        form=form,
        lemma7_bound=bound,
    )


def box_data(
    plant: ChainPlant, setting: Mapping[str, Any], form: str, *, valid: Theorem3Problem | None = None
) -> Theorem3Data:
    """The chain's data at ``setting``, the case parameters (module notes).

    ``valid`` (the valid form's compiled chain) judges a printed-form chain by the valid conditions;
    without it a printed-form chain cannot be certified.
    """
    n = plant.A0.shape[0]
    x_bar = np.asarray(setting["x_bar"], dtype=float)
    box = setting["lpv_scale"] * x_bar if form == "valid" else x_bar
    model = plant.lpv(box)
    verts = model.vertex_systems() if form == "valid" else [plant.A0 + setting["shift"] * np.eye(n)]
    return Theorem3Data(
        name=plant.name,
        form=form,
        vertices=verts,
        model=model,
        around=lambda X2: plant.lpv(np.sqrt(np.diag(X2))),
        box=box,
        x0=setting["x0"],
        u_max=setting["u_max"],
        limits=setting["u_max"],
        w_max=setting["w_max"],
        lemma7_w_max=setting["w_max"],
        params={k: setting[k] for k in PARAMS},
        certify=partial(_certificate, plant, setting, valid),
    )


def _certificate(plant: ChainPlant, p, valid, out) -> Certificate:
    """The exact check, ℰ(R) − ℰ(R_s) not empty, x(0) in it, and (printed form) the valid conditions."""
    l7, check, level = out["lemma7"], out["check"], out["x0_threshold_level"]
    edge = erosion_boundary(l7.matrices["R"], out["radius"])
    checks = {
        "sampled_check": Check(
            "sampled_check",
            check["passed"],
            check["worst"],
            "ρ(Φ_j(h)) < 1 at every vertex of the box around ℰ(P) for h ≤ h̄ (exact discretisation)",
        ),
        "threshold_set_nonempty": Check(
            "threshold_set_nonempty", len(edge) > 0, float(len(edge)), "ℰ(R) − ℰ(R_s) is not empty"
        ),
        "x0_in_threshold_set": Check(
            "x0_in_threshold_set",
            level <= 1.0,
            level,
            "max of yᵀRy over the ball of radius ε around x(0) ≤ 1: x(0) ∈ ℰ(R) − ℰ(R_s) (Theorem 3)",
        ),
    }
    if l7.form != "valid":
        checks.update(_valid_at_point(plant, valid, l7, p, out["solver"]))
    return Certificate(checks, {"volume": l7.scalars["volume"]}, {}, {"edge": edge})


def _valid_at_point(plant: ChainPlant, valid: Theorem3Problem | None, l7, p, solver) -> dict[str, Check]:
    """A printed-form chain judged by the valid conditions (module notes)."""
    B, D = plant.B, plant.D
    X1, K, R = l7.matrices["X1"], l7.matrices["K"], l7.matrices["R"]
    if valid is None:
        return {"valid form": Check("valid form", False, None, "not re-checked against the valid conditions")}
    reach = np.sqrt(np.diag(X1))
    inside = bool(np.all(reach <= np.asarray(p["x_bar"], dtype=float)))
    verts = plant.lpv(np.minimum(reach, p["x_bar"])).vertex_systems()
    point = {"X1": X1, "Y": l7.matrices["Y"], "Z": l7.matrices["G0"] @ X1, "M": None}
    n = X1.shape[0]
    gamma = p["gamma"]
    point["M"] = gamma * X1 @ np.linalg.inv(l7.matrices["X2"]) @ X1 + 1e-9 * np.eye(n)
    vals = {f"A{j}": A for j, A in enumerate(verts)}
    vals.update(delta=np.atleast_1d(p["delta"]) * np.ones(1), gq=gamma / p["w_max"] ** 2)
    decrease = [lmi for lmi in valid.lemma7.lmis if lmi.name.startswith("(70a)")]
    worst = max(m.max_eig - m.bound for m in recheck(decrease, {**point, **vals}, 1e-6).values())
    out = {
        "valid (70a) at the printed-form point": Check(
            "valid (70a) at the printed-form point",
            inside and worst <= 0.0,
            worst,
            "λ_max + margin/2 of the valid (70a) (D, one LMI per vertex of the LPV box around ℰ(R)) ≤ 0",
        )
    }
    l8 = valid.lemma8.solve(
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
