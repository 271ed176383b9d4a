"""Attractive ellipsoids with a barrier Lyapunov function under saturation: Lemma 5 (23)–(24).

The linear part u0 = Kz of the chapter 3 controller acts on the sliding-mode dynamics (21),
ż = (Ā + ΓΔ̄)z + B̄σ(u0) + F r. The LMIs give the safe set ℰ(R), R = X1⁻¹, the attractive set
ℰ(P_r), P_r = P/r² with P = X2⁻¹, and the gain K = Y R. Chapters 6 and 7 reuse them (Lemma 11,
(114a)); several sliding-mode matrices (vertices of an LPV model) give one decrease LMI each.

Notes
-----
With V = ln(1/(1 − zᵀRz)), φ = σ(u0) − u0 and Lemma 3 (ᾱ = Kz, β̄ = (K − G0)z, Δ = S⁻¹), the
proof needs, after adding γS_z(r² − zᵀPz) and subtracting it,

    Ω = [He{R(A + B̄K)} + γP, RB̄ − (K − G0)ᵀS⁻¹, RF; ⋆, −2S⁻¹, 0; ⋆, ⋆, −γ] ≺ 0.

Congruence with diag(X1, S, 1), Y = KX1, Z = G0X1 gives γX1PX1 = γX1X2⁻¹X1 in the (1,1) block, i.e.
the Schur column (γX1; −γX2). The thesis prints (X1; −X2) in (23a), which is the γ = 1 case of
that term while γ also weights r²: the two forms differ (``form="thesis"`` keeps the printed one).

Uncertainty Γ Δ̄ with Δ̄ = E Δ_c F_u, ‖Δ_c‖ ≤ δ̄ (Assumption 1) is bounded rigorously by Young's
inequality, He{ΓEΔ_cF_uX1} ⪯ λΓEEᵀΓᵀ + (δ̄²/λ) X1F_uᵀF_uX1, i.e. a term λΓEEᵀΓᵀ in ψ and a Schur
column (δ̄X1F_uᵀ; −λI). When the uncertainty is matched, ΓE = 0 and the term vanishes exactly. The
printed ψ1 has Γδ̄X1 + X1δ̄Γᵀ instead, which bounds nothing in general.

A disturbance the sliding mode cannot remove (the unmatched part ΓD w of D w, |w| ≤ w̄) enters (21)
as a bounded input. Written ω = ε w/w̄ (|ω| ≤ ε, ε the ``disturbance_weight``) it is one more
S-procedure term γ(ε² − ωᵀω) ≥ 0 beside the reference's γ(r² − ...): a column (ΓD w̄/ε; −γI) in (23a)
(valid form), and the attractive set becomes ℰ(P/(r² + ε²)), so (23d) reads (r² + ε²)X2 ⪰ X1. ε only
shares the attractive level between r and w (every ε > 0 is a valid proof). The printed form has no
such term.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace

import cvxpy as cp
import numpy as np

from ccbook._validation import as_bound, as_matrix, as_positive
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._conditions import contains_point, inside_box, inside_polytope, sector_region
from ccbook.lmi._program import Lmi, LmiProgram, block, diag, he, logdet
from ccbook.lmi._record import Check, Design
from ccbook.methods.ism._hypotheses import set_checks, valid_at_point

__all__ = ["AemProblem", "AemDesign", "AemOptions", "FORMS"]

FORMS = ("valid", "thesis")
_MATCHED_TOL = 1e-10


@dataclass(frozen=True)
class AemOptions:
    """How the LMIs of :class:`AemProblem` are written and solved (the designer's formulation).

    Parameters
    ----------
    form : {"valid", "thesis"}
    through_z0 : bool
        Add z0 ∈ ℰ(R) as a constraint (Theorem 1 assumes it).
    two_stage : bool
        Second stage: keep log det X1 within ``tolerance`` of its optimum and minimise ‖Y‖ + ‖Z‖,
        which makes the gains reproducible (the first stage fixes the ellipsoid, not the gains).
    tolerance : float
        Allowed loss of log det X1 in the second stage.
    margin : float
        The strict LMIs' margin.
    disturbance_weight : float
        ε, the unmatched disturbance's share of the attractive level (module notes).
    parametric : bool
        The vertices and the faces' bounds are Parameters: one compiled problem serves every set of
        numbers of the same structure (the number of vertices and which coordinate each face bounds),
        and :meth:`AemProblem.rebind` gives the problem for new numbers. Each face must bound one
        coordinate (b_i = ±e_k/c_i), so that b_i X b_iᵀ = (1/c_i²) X_kk stays DPP.
    """

    form: str = "valid"
    through_z0: bool = True
    two_stage: bool = False
    tolerance: float = 1e-3
    margin: float = 1e-6
    disturbance_weight: float = 0.1
    parametric: bool = False


class AemProblem:
    """The LMIs (23a)–(23d) with max log det X1 (24), compiled once with Parameters.

    Deprecated alias: ``AemDesign``, this class's old name, stays importable for one release.

    Parameters
    ----------
    vertices : sequence of ndarray, shape (N, N)
        Sliding-mode matrices (Ā for chapter 3; Ā + ΓA_j for an LPV model).
    B : array_like, shape (N, p)
    polytope : Polytope
        The constraints 𝒫 of (13), in z coordinates.
    F : array_like, shape (N, 1), optional
        Reference input (the attractive set is then ℰ(P_r) with the (23d) link to r).
    Gamma : array_like, shape (N, N), optional
        The projector Γ = I − B̄(GB̄)⁻¹G of (21); needed with ``uncertainty``.
    uncertainty : (E, F_u), optional
        Structure of Δ̄ = E Δ_c F_u with ‖Δ_c‖ ≤ δ̄; E of shape (N, q_e), F_u of shape (q_f, N).
    disturbance : int
        Number q of unmatched disturbance channels (0: none).
    name : str
    options : AemOptions
        The form of the LMIs and of the search.
    """

    def __init__(
        self,
        vertices,
        B,
        polytope: Polytope,
        *,
        F=None,
        Gamma=None,
        uncertainty=None,
        disturbance: int = 0,
        name: str = "aem",
        options: AemOptions = AemOptions(),
    ):
        form, through_z0, two_stage = options.form, options.through_z0, options.two_stage
        tolerance, margin, disturbance_weight = options.tolerance, options.margin, options.disturbance_weight
        if form not in FORMS:
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.vertices = [as_matrix("vertices", V) for V in vertices]
        N = self.vertices[0].shape[0]
        self.B = as_matrix("B", B, (N, None))
        self.F = None if F is None else as_matrix("F", F, (N, 1))
        if polytope.n != N:
            raise InvalidInput("polytope", polytope.b, f"must be a polytope in dimension {N}")
        self.polytope, self.form, self.name = polytope, form, name
        self.parametric = options.parametric
        self.axes = _face_axes(polytope.b) if self.parametric else None
        self.through_z0, self.two_stage, self.tolerance = through_z0, two_stage, tolerance
        self.Gamma = np.eye(N) if Gamma is None else as_matrix("Gamma", Gamma, (N, N))
        self.E, self.Fu = (
            (None, None)
            if uncertainty is None
            else (as_matrix("E", uncertainty[0], (N, None)), as_matrix("F_u", uncertainty[1], (None, N)))
        )
        self.young = (
            form == "valid" and self.E is not None and np.linalg.norm(self.Gamma @ self.E) > _MATCHED_TOL
        )
        self.q = int(disturbance)
        self.w_weight = float(disturbance_weight)
        self.margin = margin
        p = self.B.shape[1]
        var = {
            "X1": cp.Variable((N, N), symmetric=True, name="X1"),
            "X2": cp.Variable((N, N), symmetric=True, name="X2"),
            "Y": cp.Variable((p, N), name="Y"),
            "Z": cp.Variable((p, N), name="Z"),
            "s": cp.Variable(p, name="delta"),
        }
        if self.young:
            var["lam"] = cp.Variable(name="lambda")
        par = {"u2": cp.Parameter(p, nonneg=True), "gamma": cp.Parameter(nonneg=True)}
        if self.F is not None:
            par["r2"] = cp.Parameter(nonneg=True)
        if self.E is not None:
            par["dbar"] = cp.Parameter(nonneg=True)
        if through_z0:
            par["z0"] = cp.Parameter((N, 1))
        if self.q and form == "valid":
            par["Dw"] = cp.Parameter((N, self.q), name="Gamma D w_bar")
        if self.parametric:
            par.update({f"A{k}": cp.Parameter((N, N), name=f"A{k}") for k in range(len(self.vertices))})
            par["faces"] = cp.Parameter(len(self.axes), nonneg=True, name="faces")
        self.lmis = self._lmis(N, p, form)
        self.valid_lmis = self.lmis if form == "valid" else self._lmis(N, p, "valid")
        self.program = LmiProgram(
            name, var, par, lmis=self.lmis, objective=lambda v: cp.log_det(v["X1"]), margin=margin
        )
        self.stage2 = None
        if two_stage:
            par2 = dict(par, L=cp.Parameter())
            keep = Lmi(
                "log det X1 near its optimum",
                lambda v: v["L"] - logdet(v["X1"]),
                strict=False,
                elementwise=True,
            )
            self.stage2 = LmiProgram(
                name,
                var,
                par2,
                lmis=[*self.lmis, keep],
                objective=lambda v: -cp.norm(v["Y"], "fro") - cp.norm(v["Z"], "fro"),
                margin=margin,
            )

    def _decrease(self, A, form):
        B, F, Gam = self.B, self.F, self.Gamma
        thesis = form == "thesis"
        young = not thesis and self.E is not None and np.linalg.norm(Gam @ self.E) > _MATCHED_TOL

        def build(v):
            X1, S = v["X1"], diag(v["s"])
            psi = he((v[A] if isinstance(A, str) else A) @ X1 + B @ v["Y"])
            if self.E is not None and thesis:
                psi = psi + v["dbar"] * he(Gam @ X1)
            if young:
                GE = Gam @ self.E
                psi = psi + v["lam"] * (GE @ GE.T)
            cols = [B @ S - v["Y"].T + v["Z"].T]
            diagonal = [-2 * S]
            if F is not None:
                cols.append(F)
                diagonal.append(-v["gamma"] * np.eye(1))
            if self.q and not thesis:
                cols.append(v["Dw"] / self.w_weight)
                diagonal.append(-v["gamma"] * np.eye(self.q))
            cols.append(X1 if thesis else v["gamma"] * X1)
            diagonal.append(-v["X2"] if thesis else -v["gamma"] * v["X2"])
            if young:
                cols.append(v["dbar"] * X1 @ self.Fu.T)
                diagonal.append(-v["lam"] * np.eye(self.Fu.shape[0]))
            m = len(cols)
            rows = [[psi, *cols]]
            for i in range(m):
                rows.append(
                    [None] * (i + 1) + [diagonal[i]] + [_zeros(cols[i], cols[j]) for j in range(i + 1, m)]
                )
            return block(rows)

        return build

    def _lmis(self, N: int, p: int, form: str) -> list[Lmi]:
        lmis = [
            Lmi(
                f"(23a)[{k}]" if len(self.vertices) > 1 else "(23a)",
                self._decrease(f"A{k}" if self.parametric else A, form),
            )
            for k, A in enumerate(self.vertices)
        ]
        lmis += sector_region(p)
        lmis += inside_box(self.axes) if self.parametric else inside_polytope(self.polytope.b)
        if self.F is not None:
            lmis.append(Lmi("(23d)", lambda v: v["r2"] * v["X2"] - v["X1"]))
        if self.through_z0:
            lmis.append(contains_point())
        return lmis

    def level(self, r=0.0, form: str | None = None) -> float:
        """r² (+ ε² with an unmatched disturbance in the valid form): ℰ(P_r) = ℰ(P / level)."""
        return float(r) ** 2 + (self.w_weight**2 if self.q and (form or self.form) == "valid" else 0.0)

    def values(self, u0max, gamma, r=0.0, *, dbar=0.0, z0=None, Dw=None, form=None) -> dict:
        """The Parameter values for a solve (u0max per input; r, z0 and ΓD w̄ where the design has them)."""
        p, N = self.B.shape[1], self.B.shape[0]
        out = {"u2": as_bound("u0max", u0max, p, positive=False) ** 2, "gamma": as_positive("gamma", gamma)}
        if self.F is not None:
            out["r2"] = self.level(r, form)
        if self.q:
            out["Dw"] = np.zeros((N, self.q)) if Dw is None else np.asarray(Dw, float).reshape(N, self.q)
        if self.E is not None:
            out["dbar"] = float(dbar)
        if self.through_z0:
            if z0 is None:
                raise InvalidInput("z0", z0, "is required: the design was built through z0")
            out["z0"] = np.asarray(z0, float).reshape(-1, 1)
        if self.parametric:
            out.update({f"A{k}": A for k, A in enumerate(self.vertices)})
            out["faces"] = self.polytope.b[np.arange(len(self.axes)), self.axes] ** 2
        return out

    def rebind(self, vertices, polytope: Polytope) -> AemProblem:
        """The same problem for other vertices and faces of its structure, sharing the compiled programs.

        Parameters
        ----------
        vertices : sequence of ndarray, shape (N, N)
            As many as this problem's.
        polytope : Polytope
            Faces bounding the same coordinates, in the same order.

        Returns
        -------
        AemProblem
            A shallow copy whose solves feed these numbers to the Parameters (``parametric`` only).
        """
        vertices = [as_matrix("vertices", V, self.vertices[0].shape) for V in vertices]
        if not self.parametric:
            raise InvalidInput("parametric", False, "rebind needs a problem built with parametric=True")
        if len(vertices) != len(self.vertices):
            raise InvalidInput("vertices", len(vertices), f"must be {len(self.vertices)} matrices")
        if polytope.n != self.polytope.n or _face_axes(polytope.b) != self.axes:
            raise InvalidInput("polytope", polytope.b, f"must bound the coordinates {self.axes} in order")
        out = copy.copy(self)
        out.vertices, out.polytope = vertices, polytope
        return out

    def solve(self, u0max, gamma, r=0.0, *, dbar=0.0, z0=None, solver: str = "CLARABEL", Dw=None) -> Design:
        """Solve (24) (and the second stage) and return the checked design.

        ``Dw`` (shape (N, q)) is ΓD w̄, the unmatched disturbance input of a design built with
        ``disturbance=q``. ``z0`` is a constraint when the design was built ``through_z0``; otherwise
        it is only checked (a design whose z(0) lies outside ℰ(R) is flagged by ``x0_in_safe_set``).

        Raises
        ------
        InfeasibleDesign
            No certificate for these values (or a point that fails the numpy re-check).
        """
        vals = self.values(u0max, gamma, r, dbar=dbar, z0=z0, Dw=Dw)
        sol = self.program.solve(vals, solver=solver)
        elapsed = sol.solve_time
        if self.stage2 is not None:
            vals["L"] = logdet(sol.values["X1"]) - self.tolerance
            sol = self.stage2.solve(vals, solver=solver)
            elapsed += sol.solve_time
        return self._design(sol, vals, r, z0=z0, solver=solver, elapsed=elapsed)

    def _design(self, sol, vals, r, *, z0, solver, elapsed) -> Design:
        X1, X2 = sol.values["X1"], sol.values["X2"]
        R, P = np.linalg.inv(X1), np.linalg.inv(X2)
        R, P = 0.5 * (R + R.T), 0.5 * (P + P.T)
        K, G0 = sol.values["Y"] @ R, sol.values["Z"] @ R
        mats = {"R": R, "P": P, "K": K, "G0": G0, "X1": X1, "X2": X2, "u0max": np.sqrt(vals["u2"])}
        if self.F is not None and self.level(r) > 0:
            mats["P_r"] = P / self.level(r)
        scalars = {"log_det_X1": logdet(X1), "gamma": vals["gamma"], "delta": float(sol.values["s"][0])}
        design = replace(
            sol.to_design(self.name, self.form, mats, scalars=scalars, params={"form": self.form}),
            solver=solver,
            solve_time=elapsed,
        )
        checks = self.checks(design, r, z0)
        if self.form == "thesis":
            checks.update(valid_at_point(self, sol.values, vals))
        return replace(design, checks=checks)

    def checks(self, design: Design, r=0.0, z0=None) -> dict[str, Check]:
        """The set-level facts Theorem 1 needs, for any (R, P, K, G0), e.g. the thesis's printed ones."""
        return set_checks(self, design, r, z0=z0)

    def check_printed(self, X1, X2, Y, *, delta, u0max, gamma, r=0.0, dbar=0.0, z0=None, solver="CLARABEL"):
        """Re-check printed numbers (R, P, K, δ, γ): search only the unprinted Z (and λ) for the best margin.

        Returns ``(margins, point)``: the numpy re-check of every LMI at the Z that maximises the
        margin of the strict ones, whether or not they pass; the printed numbers satisfy this form
        exactly when every margin passes.
        """
        p, N = self.B.shape[1], self.B.shape[0]
        fixed = {
            "X1": np.asarray(X1, float),
            "X2": np.asarray(X2, float),
            "Y": np.asarray(Y, float),
            "s": np.broadcast_to(np.asarray(delta, float), (p,)).copy(),
        }
        fixed.update(self.values(u0max, gamma, r, dbar=dbar, z0=z0))
        free = {"Z": cp.Variable((p, N))}
        if self.young:
            free["lam"] = cp.Variable()
        lmis = [replace(lmi, build=lambda v, lmi=lmi: lmi.build({**fixed, **v})) for lmi in self.lmis]
        sol = LmiProgram("printed numbers", free, {}, lmis=lmis, maximize_margin=True).solve(
            {}, solver, require=False
        )
        return sol.margins, {**fixed, **sol.values}


def _face_axes(b) -> tuple[int, ...]:
    """The coordinate each face b_i = ±e_k/c_i bounds; ``InvalidInput`` for any other face."""
    b = np.asarray(b, float)
    axes = tuple(int(k) for k in np.argmax(np.abs(b), axis=1))
    if np.count_nonzero(b) != len(axes) or not np.all(b[np.arange(len(axes)), axes] != 0):
        raise InvalidInput("polytope", b, "parametric faces must each bound one coordinate (b_i = ±e_k/c_i)")
    return axes


def _zeros(a, b):
    return np.zeros((a.shape[1], b.shape[1]))


AemDesign = AemProblem  # deprecated alias (the old name), kept for one release
