"""Chapter 7: the LPV description (104) of the unicycle's error dynamics and Lemma 11 (114).

The error dynamics (101) have A(ρ1) = ρ11 E31 + ρ12 (E23 − E32) with ρ11 = v_d sinc e1 and
ρ12 = (1 + d1)ω. On the admissible set the parameters are bounded:

- ρ12 ∈ [−(1 + d_max)ω_max, (1 + d_max)ω_max] (|ω| ≤ ω_max, −1 < d1 ≤ d_max);
- ρ11 ∈ [v̲_d s̲, v̄_d] with s̲ = min sinc e1: sinc(ē1) on |e1| ≤ ē1 < π, or −0.2172 (at e1 ≈ 4.493)
  with e1 unconstrained, where the lower end becomes v̄_d s̲ < 0.

The convex polytopic method (:mod:`ccbook.core.lpv`) writes A(ρ1) = A0 + Σ_j α_j A_j with
A0 = c E31 (c the midpoint of the ρ11 range, so A0 is Metzler and (A0, B) is controllable:
Assumption 9) and four vertices A_j. With G = Bᵀ the projector is Γ = I − BG = diag(0, 0, 1), so
the sliding-mode dynamics (112) have the vertices A0 + ΓA_j = ρ11^(j) E31 − ρ12^(j) E32: one
decrease LMI (114a) per vertex is a proof for every convex mix. The printed (114a) replaces them by
the single matrix A0 + A_max Γ (A_max a scalar), the shift chapter 5 showed is not a bound.

Lemma 11 is Lemma 5 without the reference column: after the sliding mode nothing drives (112), and
the γ-term then asks for a decay V̇ ≤ −γeᵀPe. X2 is unbounded without a link to X1, so ℰ(P) ⊂ ℰ(R)
(X2 ⪯ X1, the (23d) of chapter 3 with r = 1) closes the problem; it is implemented as a zero
reference column of :class:`~ccbook.methods.ism.aem.AemDesign` with r = 1.
"""

from __future__ import annotations

from dataclasses import replace

import cvxpy as cp
import numpy as np

from ccbook.core.lpv import PolytopicModel, Scheduling, polytopic_model
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi.program import LmiProgram, recheck
from ccbook.lmi.record import Check, Design
from ccbook.methods.ism.aem import AemDesign
from ccbook.methods.ism.law import projector, sliding_matrix
from ccbook.sim.unicycle import B, sinc
from ccbook.thesis.ch7 import printed_vertex
from ccbook.validation import as_positive

__all__ = ["SINC_MIN", "umr_lpv", "a_max", "f_max", "error_polytope", "Lemma11Design"]

#: min over e1 of sin(e1)/e1, at the first root of tan e1 = e1 (e1 ≈ 4.4934)
SINC_MIN = float(np.sin(4.493409457909064) / 4.493409457909064)

_E31 = np.zeros((3, 3))
_E31[2, 0] = 1.0
_ROT = np.zeros((3, 3))
_ROT[1, 2], _ROT[2, 1] = 1.0, -1.0


def umr_lpv(v_range, omega_max: float, d_max: float, *, e1_bar: float | None = None) -> PolytopicModel:
    """A0 and the four A_j of (104) derived from the reference and velocity bounds.

    Parameters
    ----------
    v_range : (float, float)
        v̲_d, v̄_d of (98), 0 < v̲_d ≤ v̄_d.
    omega_max : float
        ω_max of 𝒲.
    d_max : float
        Slip bound, 0 ≤ d_max < 1.
    e1_bar : float, optional
        |e1| ≤ ē1 < π on the safe set; ``None`` for e1 unconstrained (as printed).

    Returns
    -------
    PolytopicModel
        ``weights`` and ``matrix`` take ρ1 = (ρ11, ρ12) of shape (..., 2).
    """
    v_lo, v_hi = (float(v) for v in v_range)
    if not 0 < v_lo <= v_hi:
        raise InvalidInput("v_range", v_range, "needs 0 < v̲_d ≤ v̄_d (the reference must keep moving)")
    omega_max = as_positive("omega_max", omega_max)
    if not 0 <= d_max < 1:
        raise InvalidInput("d_max", d_max, "must satisfy 0 ≤ d_max < 1")
    if e1_bar is None:
        s_lo = SINC_MIN
    else:
        if not 0 < e1_bar < np.pi:
            raise InvalidInput("e1_bar", e1_bar, "must lie in (0, π)")
        s_lo = sinc(float(e1_bar))
    lo = v_lo * s_lo if s_lo >= 0 else v_hi * s_lo
    c = 0.5 * (lo + v_hi)
    w = (1.0 + d_max) * omega_max
    terms = [
        Scheduling(f"v_d sinc e1 − {c:.4g} at (3, 1)", _E31, lambda r: r[..., 0] - c, lo - c, v_hi - c),
        Scheduling("(1 + d1) ω at (2, 3), −(1 + d1) ω at (3, 2)", _ROT, lambda r: r[..., 1], -w, w),
    ]
    return polytopic_model(c * _E31, terms)


def a_max(model: PolytopicModel, matched: bool = True) -> float:
    """A_max of Lemma 10: max over convex weights of ‖G Σ_j α_j A_j‖ (G = Bᵀ), or Σ α_j*‖A_j‖.

    ``matched=True`` bounds what (108) needs, ‖G Σ α_j A_j e‖ ≤ A_max‖e‖ (max_j ‖GA_j‖, by convexity
    of the norm); ``matched=False`` is the printed definition max_j ‖A_j‖, larger but also a bound.
    """
    G = sliding_matrix(B)
    mats = [G @ Aj if matched else Aj for Aj in model.vertices]
    return float(max(np.linalg.norm(M, 2) for M in mats))


def f_max(d_max: float, v_max: float, omega_max: float, *, form: str = "valid") -> float:
    """F_max ≥ ‖F(ρ2) d‖ = ‖(ω d1, v d2)‖ for |d_i| ≤ d_max, |v| ≤ v_max, |ω| ≤ ω_max.

    ``"valid"``: d_max·√(v_max² + ω_max²) (the 2-norm the unit-vector law needs); ``"thesis"``:
    the printed d_max·max(v_max, ω_max), which is smaller.
    """
    if form == "thesis":
        return float(d_max * max(v_max, omega_max))
    return float(d_max * np.hypot(v_max, omega_max))


def error_polytope(xy, e1_bar: float | None = None, e_box: float | None = None) -> Polytope:
    """The faces of ℰ (102) in e: |e2|, |e3| ≤ xy; optionally |e1| ≤ ē1 and |e_i| ≤ e_box for all i."""
    upper = np.array([np.inf, float(xy), float(xy)])
    if e1_bar is not None:
        upper[0] = float(e1_bar)
    if e_box is not None:
        upper = np.minimum(upper, float(e_box))
    rows = [s * np.eye(3)[i] / upper[i] for i in range(3) if np.isfinite(upper[i]) for s in (1.0, -1.0)]
    return Polytope(np.array(rows))


class Lemma11Design:
    """The LMIs (114) with max log det X1, valid (one LMI per vertex) or printed (A_max shift).

    Parameters
    ----------
    model : PolytopicModel
        From :func:`umr_lpv`.
    polytope : Polytope
        Faces of ℰ in e (:func:`error_polytope`).
    form : {"valid", "thesis"}
    a_max_printed : float, optional
        The scalar of the printed shift (default: :func:`a_max` of the model, printed definition).
    through_e0 : bool
        Impose e(0) ∈ ℰ(R).
    two_stage : bool
        Second stage: the same ℰ(R) (within 1e-3 of log det), smallest ‖Y‖ + ‖Z‖.
    scale : float
        The LMIs are solved for ẽ = e/scale (faces, u0_max and e(0) divided by it), so that a small
        safe set meets the absolute LMI margin of 1e-6 with the same relative accuracy; X1, X2 are
        multiplied by scale², R, P divided by it; K and G0 are unchanged (u0 = K̃ẽ·scale = K̃e).
    """

    def __init__(
        self,
        model,
        polytope,
        form="valid",
        *,
        a_max_printed=None,
        through_e0=False,
        two_stage=True,
        scale=1.0,
    ):
        if form not in ("valid", "thesis"):
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.model, self.form, self.polytope = model, form, polytope
        self.scale = as_positive("scale", scale)
        scaled = Polytope(polytope.b * self.scale)
        self.G = sliding_matrix(B)
        self.Gamma = projector(B, self.G)
        self.vertices = [model.A0 + self.Gamma @ Aj for Aj in model.vertices]
        shift = a_max(model, matched=False) if a_max_printed is None else float(a_max_printed)
        self.shift = shift
        used = self.vertices if form == "valid" else [printed_vertex(model.A0, shift, self.Gamma)]
        common = {"F": np.zeros((3, 1)), "Gamma": self.Gamma, "through_z0": through_e0, "name": "lemma11"}
        self.aem = AemDesign(used, B, scaled, form="valid", two_stage=two_stage, **common)
        self.judge = (
            self.aem if form == "valid" else AemDesign(self.vertices, B, scaled, form="valid", **common)
        )

    def solve(self, u0max, gamma, e0=None, *, solver: str = "CLARABEL") -> Design:
        """Solve (114) for u0_max = (u0_1max, u0_2max) and γ; the printed form is judged by the valid one."""
        k = self.scale
        u0 = np.asarray(u0max, float) / k
        e0 = None if e0 is None else np.asarray(e0, float) / k
        design = self.aem.solve(u0, gamma, r=1.0, z0=e0, solver=solver)
        checks = dict(design.checks)
        if self.form == "thesis":
            worst = self.valid_margin(design, u0, gamma, e0=e0, solver=solver)
            checks["valid (114a) at this point"] = Check(
                "valid (114a) at this point",
                worst <= -5e-7,
                worst,
                "largest eigenvalue of the vertex LMIs A0 + ΓA_j at the printed form's X1, X2, Y (best δ, Z)",
            )
        m = design.matrices
        mats = dict(m, Gamma=self.Gamma, A0=self.model.A0, u0max=m["u0max"] * k)
        mats.update(X1=m["X1"] * k**2, X2=m["X2"] * k**2, R=m["R"] / k**2, P=m["P"] / k**2)
        mats.pop("P_r", None)
        return replace(design, form=self.form, checks=checks, matrices=mats)

    def valid_margin(self, design: Design, u0max, gamma, *, e0=None, solver: str = "CLARABEL") -> float:
        """λ_max of the valid vertex LMIs at X1, X2, Y of ``design`` (δ and Z chosen for the best margin).

        ``design``, ``u0max`` and ``e0`` are in the solver's units (see ``scale``).
        """
        X1, X2 = design.matrices["X1"], design.matrices["X2"]
        fixed = {"X1": X1, "X2": X2, "Y": design.matrices["K"] @ X1}
        fixed.update(self.judge.values(u0max, gamma, r=1.0, z0=e0))
        free = {"Z": cp.Variable((2, 3)), "s": cp.Variable(2)}
        lmis = [replace(m, build=lambda v, m=m: m.build({**fixed, **v})) for m in self.judge.lmis]
        sol = LmiProgram("judge", free, {}, lmis=lmis, maximize_margin=True).solve({}, solver, require=False)
        point = {**fixed, **sol.values} if sol.values else None
        if point is None:
            return float("inf")
        strict = [m for m in recheck(lmis, point).values() if m.strict]
        return float(max(m.max_eig for m in strict))
