"""Chapter 7: the LPV description (104) of the unicycle's error dynamics and Lemma 11 (114).

The LPV description (104) of the error dynamics (101), A0 = c E31 with c the midpoint of the ρ11
range (so A0 is Metzler and (A0, B) is controllable: Assumption 9) and four vertices A_j, is
:func:`ccbook.sim._unicycle_lpv.umr_lpv` (shared with chapter 8), as is the slip bound F_max; both are
re-exported here. With G = Bᵀ the projector is Γ = I − BG = diag(0, 0, 1), so the sliding-mode
dynamics (112) have the vertices A0 + ΓA_j = ρ11^(j) E31 − ρ12^(j) E32: one decrease LMI (114a) per
vertex is a proof for every convex mix. The printed (114a) replaces them by the single matrix
A0 + A_max Γ (A_max a scalar), the shift chapter 5 showed is not a bound.

Lemma 11 is Lemma 5 without the reference column: after the sliding mode nothing drives (112), and
the γ-term then asks for a decay V̇ ≤ −γeᵀPe. X2 is unbounded without a link to X1, so ℰ(P) ⊂ ℰ(R)
(X2 ⪯ X1, the (23d) of chapter 3 with r = 1) closes the problem; it is implemented as a zero
reference column of :class:`~ccbook.methods.ism._aem.AemProblem` with r = 1.
"""

from __future__ import annotations

import copy
from dataclasses import replace

import cvxpy as cp
import numpy as np

from ccbook._validation import as_positive
from ccbook.core._lpv import PolytopicModel
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._program import LmiProgram, recheck
from ccbook.lmi._record import Check, Design
from ccbook.methods.ism._aem import AemOptions, AemProblem
from ccbook.methods.ism._law import projector, sliding_matrix
from ccbook.sim._unicycle import B
from ccbook.sim._unicycle_lpv import SINC_MIN, f_max, umr_lpv
from ccbook.thesis.ch7 import printed_vertex

__all__ = ["SINC_MIN", "umr_lpv", "a_max", "f_max", "error_polytope", "Lemma11Problem", "Lemma11Design"]


def a_max(model: PolytopicModel, matched: bool = True) -> float:
    """A_max of Lemma 10: max over convex weights of ‖G Σ_j α_j A_j‖ (G = Bᵀ), or Σ α_j*‖A_j‖.

    ``matched=True`` bounds what (108) needs, ‖G Σ α_j A_j e‖ ≤ A_max‖e‖ (max_j ‖GA_j‖, by convexity
    of the norm); ``matched=False`` is the printed definition max_j ‖A_j‖, larger but also a bound.

    Parameters
    ----------
    model : PolytopicModel
        The error system's vertices A_j (:func:`umr_lpv`).
    matched : bool
        The bound of the matched part ‖G A_j‖ (True) or the printed max_j ‖A_j‖ (False).

    Returns
    -------
    float
        A_max (1/s).

    Examples
    --------
    >>> round(a_max(umr_lpv((0.1044, 0.3354), omega_max=3.0, d_max=0.8)), 3)  # (1 + d_max)ω_max
    5.4
    """
    if not matched:
        return model.a_max()
    G = sliding_matrix(B)
    return float(max(np.linalg.norm(G @ Aj, 2) for Aj in model.vertices))


def error_polytope(xy, e1_bar: float | None = None, e_box: float | None = None) -> Polytope:
    """The faces of ℰ (102) in e: |e2|, |e3| ≤ xy; optionally |e1| ≤ ē1 and |e_i| ≤ e_box for all i.

    Parameters
    ----------
    xy : float
        The bound of |e2| and |e3| [m], positive.
    e1_bar : float, optional
        The bound ē1 of |e1| [rad] (no face when omitted).
    e_box : float, optional
        A bound of every |e_i| (the smaller bound wins).

    Returns
    -------
    Polytope
        ℰ = {e : b e ≤ 1}, two faces per bounded coordinate.
    """
    upper = np.array([np.inf, float(xy), float(xy)])
    if e1_bar is not None:
        upper[0] = float(e1_bar)
    if e_box is not None:
        upper = np.minimum(upper, float(e_box))
    rows = [s * np.eye(3)[i] / upper[i] for i in range(3) if np.isfinite(upper[i]) for s in (1.0, -1.0)]
    return Polytope(np.array(rows))


class Lemma11Problem:
    """The LMIs (114) with max log det X1, valid (one LMI per vertex) or printed (A_max shift).

    Deprecated alias: ``Lemma11Design``, this class's old name, stays importable for one release.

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
    parametric : bool
        The vertices and the faces' bounds are Parameters (:class:`~ccbook.methods.ism._aem.AemOptions`
        ``parametric``), and :meth:`rebind` re-uses the compiled LMIs for other numbers. Off for the
        printed form: its single shifted vertex as a Parameter leaves Clarabel inaccurate on the UMR
        cases (v_max, κ and the shares do not enter its LMIs; ω_max and d_max do, and compile).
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
        parametric=False,
    ):
        if form not in ("valid", "thesis"):
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.form = form
        self.G = sliding_matrix(B)
        self.Gamma = projector(B, self.G)
        self._bind(model, polytope, a_max_printed, scale)
        common = {"F": np.zeros((3, 1)), "Gamma": self.Gamma, "name": "lemma11"}
        options = AemOptions("valid", through_z0=through_e0, two_stage=two_stage, parametric=parametric)
        self.aem = AemProblem(self._used(), B, self._scaled(), options=options, **common)
        judge = AemOptions("valid", through_z0=through_e0, parametric=parametric)
        self.judge = (
            self.aem
            if form == "valid"
            else AemProblem(self.vertices, B, self._scaled(), options=judge, **common)
        )

    def _bind(self, model, polytope, a_max_printed, scale) -> None:
        self.model, self.polytope = model, polytope
        self.scale = as_positive("scale", scale)
        self.vertices = [model.A0 + self.Gamma @ Aj for Aj in model.vertices]
        self.shift = a_max(model, matched=False) if a_max_printed is None else float(a_max_printed)

    def _scaled(self) -> Polytope:
        return Polytope(self.polytope.b * self.scale)

    def _used(self) -> list:
        return (
            self.vertices if self.form == "valid" else [printed_vertex(self.model.A0, self.shift, self.Gamma)]
        )

    def rebind(self, model, polytope, *, a_max_printed=None, scale=1.0) -> Lemma11Problem:
        """The same problem for another model and faces of its structure, without a new compile.

        The vertices and the faces' bounds are Parameters of the compiled LMIs
        (a problem built ``parametric``): a model with as many vertices and a polytope bounding the
        same coordinates re-solve the same programs.

        Parameters
        ----------
        model, polytope, a_max_printed, scale
            As in the constructor.

        Returns
        -------
        Lemma11Problem
            A shallow copy sharing the compiled programs.
        """
        out = copy.copy(self)
        out._bind(model, polytope, a_max_printed, scale)
        out.aem = self.aem.rebind(out._used(), out._scaled())
        out.judge = out.aem if self.form == "valid" else self.judge.rebind(out.vertices, out._scaled())
        return out

    def solve(self, u0max, gamma, e0=None, *, solver: str = "CLARABEL") -> Design:
        """Solve (114) for u0_max = (u0_1max, u0_2max) and γ; the printed form is judged by the valid one.

        Parameters
        ----------
        u0max : array_like, shape (2,)
            (u0_1max, u0_2max), the linear part's budget per channel.
        gamma : float
            γ > 0 of (114).
        e0 : array_like, shape (3,), optional
            The initial error, required in ℰ(R).
        solver : str
            The cvxpy solver.

        Returns
        -------
        Design
        """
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

        Parameters
        ----------
        design : Design
            A design of this problem.
        u0max : array_like, shape (2,)
        gamma : float
        e0 : array_like, shape (3,), optional
            As in :meth:`solve`.
        solver : str
            The cvxpy solver.

        Returns
        -------
        float
            Negative when the valid LMIs hold at the design's X1, X2, Y.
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


Lemma11Design = Lemma11Problem  # deprecated alias (the old name), kept for one release
