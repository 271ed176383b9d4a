"""A certified design of the IP-based feedback (37): invariance of ℛ imposed on every piece of (35).

ℛ = {ẑ : ẑᵀX⁻¹ẑ ≤ 1}, X diagonal, and the law û = K0 ẑ + K1 ẑ⁺ + K2 ẑ⁻ (S1 = 0), K_i = Y_iᵀX⁻¹.
The discretisation error is not a budget checked after the solve: it is part of the map that is
solved for. On the orthant s of ẑ, (35) under (37) is

    ẑ₊ = (Ā0 + 𝒢G_s + B̄K_s) ẑ + δ_k + Φ̃ w,    w = diag(σ) c,    c = (C_s + ℬK_s) ẑ + δ,

Φ̃ = diag(−1, …, 1) Φ*, σ the sign pattern of the velocity c (:mod:`ccbook.methods.interval._pieces`), so
w_j² ≤ c_j² for every σ. Invariance — V(ẑ₊) ≤ 1 whenever V(ẑ) ≤ 1, for every w allowed — follows by the
S-procedure with one multiplier λ for ℛ and a diagonal multiplier U⁻¹ ⪰ 0 for w_j² ≤ c_j²; a Schur
complement and the congruence diag(X, 1, U, I, I) give one LMI per orthant, linear in (X, Y_i, U_s):

    [ λX     0      0       XA_sᵀ + Y_sB̄ᵀ   XC_sᵀ + Y_sℬᵀ ]
    [ ⋆    1 − λ    0          δ_kᵀ              δᵀ       ]
    [ ⋆      ⋆      U_s        U_sΦ̃ᵀ             0        ]  ⪰ 0,     Y_s = Y0 + S Y1 − (I − S) Y2.   (F)
    [ ⋆      ⋆      ⋆           X                0        ]
    [ ⋆      ⋆      ⋆           ⋆               U_s       ]

The program solves the equivalent 13 × 13 LMI (R) of the Notes, the Schur complement of (F) in its third
block (``form="full"`` keeps (F), the cross-check of the tests), on the 3^n orthants that hold intervals
((O) of the Notes; the checks still cover all 256 pieces).

With it: every interval of ℛ inside a shrunk box, r_i X r_iᵀ ≤ κ_i² (κ leaves room for the motion
between samples), |u| ≤ u_max on ℛ (Y_sᵀX⁻¹Y_s ≤ u_max², one LMI per orthant), trace X maximised.

Notes
-----
**(F) ⟺ (R), for every value of the variables.** Write M for the matrix of (F) with its blocks in the
order (a, b, c, d, e) printed there. Block c = U_s is diagonal and its only off-diagonal block is
(c, d) = U_sΦ̃ᵀ. By the generalised Schur complement, M ⪰ 0 if and only if U_s ⪰ 0,
(I − U_sU_s⁺)U_sΦ̃ᵀ = 0 and M/U_s ⪰ 0, where M/U_s is M with row and column c removed and its (d, d)
block X replaced by X − (U_sΦ̃ᵀ)ᵀU_s⁺(U_sΦ̃ᵀ) = X − Φ̃U_sΦ̃ᵀ (U_sU_s⁺U_s = U_s). The range condition
holds for every U_s (U_sΦ̃ᵀ lies in the range of U_s), and U_s ⪰ 0 is the (e, e) block of M/U_s, so
M ⪰ 0 ⟺ M/U_s ⪰ 0, i.e.

    [ λX     0       XA_sᵀ + Y_sB̄ᵀ   XC_sᵀ + Y_sℬᵀ ]
    [ ⋆    1 − λ        δ_kᵀ              δᵀ       ]  ⪰ 0,                                          (R)
    [ ⋆      ⋆      X − Φ̃U_sΦ̃ᵀ           0        ]
    [ ⋆      ⋆          ⋆               U_s       ]

still linear in (X, Y_i, U_s): Φ̃U_sΦ̃ᵀ = Σ_j u_j φ̃_jφ̃_jᵀ is entered as Ψu_s, Ψ the Parameter of shape
(m², m) whose column j is vec(φ̃_jφ̃_jᵀ) (a Parameter times a variable, so the program stays DPP). The
feasible sets of (F) and (R) are the same, hence so are the optimum and every certificate; only the
solver's numbers differ, at its tolerance (the tightening 10⁻⁷ is applied to (R) instead of (F), and
(R) ⪰ 10⁻⁷ I still implies (F) ⪰ 0, since then U_s ⪰ 10⁻⁷ I ≻ 0). (R) has 13 rows instead of 17; with
Clarabel's chordal decomposition not compacted (``SOLVER_OPTIONS``) one re-solve takes about 0.6 of the
CPU time of (F) with the default settings, in fewer iterations (``python -m ccbook bench ip-example``).

**(O) The LMIs on the orthants that hold intervals.** The controller's ẑ = (x̲, x̄) is an interval,
x̲ ≤ x̄ (it contains x). An orthant s with s_i = 1 (x̲_i ≥ 0) and s_{n+i} = 0 (x̄_i < 0) holds no
interval, so of the 2^{2n} orthants 3^n matter (:func:`interval_orthants`: 9 of 16 for n = 2). The
program imposes (R) and |u| ≤ u_max on those 3^n only (``orthants="intervals"``, the default): 18 LMIs
instead of 32. That program is a relaxation of the one on all 2^{2n} orthants (every point feasible
there is feasible here), so its trace X is at least as large. The certificate is not relaxed: the
checks still evaluate all 4^{2n} = 256 pieces of (35)+(37) over the whole of ℛ, the 112 pieces of the
dropped orthants included, so a design that passes them is certified by the same argument as before,
without using x̲ ≤ x̄ at all. When the reduced program's design is not certified, :meth:`solve` solves the
program on all orthants (``orthants="all"``, compiled on first use) and returns that design: the
certified state of a setting is never lost to the reduction. On the Explore sliders' range (20 settings
of h, u_max, w̲, w̄ and pairs) the reduced program certified wherever the full one did, trace X larger
by at most 5·10⁻⁴ (relative), each re-solve about 40 % faster.

**Why ẑ → −ẑ halves nothing here.** Orthant s carries A_s = Ā0 + 𝒢G_s + B̄K_s and C_s = 𝒜0 + G_s
(module docstring; G_s = 𝒜1S − 𝒜2(I − S), K_s likewise); −ẑ lies in orthant 1 − s. The congruences
diag(I, −1, I, I) and diag(−I, 1, I, I) of (R) flip the signs of (δ_k, δ) and of the blocks
(A_sX + B̄Y_sᵀ, C_sX + ℬY_sᵀ), so the LMI of 1 − s is that of s, for every X, Y_i, with U_{1−s} = U_s,
when A_{1−s} = ±A_s and C_{1−s} = ±C_s for the design's gains. The + sign needs
(𝒢(𝒜1 + 𝒜2) + B̄(K1 + K2))(I − 2S) = 0, i.e. 𝒢(𝒜1 + 𝒜2) = −B̄(K1 + K2), impossible with the rank-p
B̄ when 𝒢(𝒜1 + 𝒜2) has rank above p (rank 2 here, p = 1); the − sign needs A_s + A_{1−s} =
2Ā0 + 𝒢(𝒜1 − 𝒜2) + B̄(2K0 + K1 − K2) = 0, impossible for the same reason (Ā0 = e^{𝒜0h} is invertible).
The symmetry of the interval predictor itself is Π: (x̲, x̄) ↦ (−x̄, −x̲); it maps δ to Πδ, which is ±δ
only for symmetric disturbance bounds w̲ = −w̄ (and it needs a Π-invariant X), not for the default
(−0.15, 0.25). Neither halves the program for every setting, so it keeps one LMI pair per orthant of (O).

λ enters as λX, so it is searched: a fixed list of values, stopped early when trace X reaches the cap the
box allows. κ starts at 1 and is lowered by the measured inter-sample excursion, at most
``KAPPA_STEPS`` times. ẑ is scaled by the box (ζ = Tẑ, T = diag(1/x̄, 1/x̄)) so that every block is of
order one; Clarabel then solves it reliably (unscaled, it stops with numerical errors at small h).
The h-dependent matrices enter as Parameters: the problem is compiled once, for every h.

The certificate is not the solver's word: the Design's checks evaluate, with numpy, the exact worst case
of V(ẑ₊) over ℛ on each of the 2^{2n} × 2^{2n} affine pieces, the inter-sample bound, ℛ in 𝒳 and
|u| ≤ u_max on ℛ in closed form (:func:`ccbook.methods.interval._pieces.invariance_checks`).
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._program import Lmi, LmiProgram, block, diag
from ccbook.lmi._record import Design
from ccbook.methods.interval._certificate import invariance_checks
from ccbook.methods.interval._intersample import excursion_peak
from ccbook.methods.interval._pieces import closed_loop_pieces
from ccbook.methods.interval._predictor import SampledPredictor, sign_patterns
from ccbook.methods.interval._safe_set import interval_faces

__all__ = [
    "CertifiedIntervalProblem",
    "CertifiedIntervalDesign",
    "LAMBDAS",
    "KAPPA_STEPS",
    "FORMS",
    "ORTHANTS",
    "SOLVER_OPTIONS",
    "interval_orthants",
]

#: the values of the S-procedure multiplier λ the bounded 1-D search may try (at most all of them)
LAMBDAS = (0.8, 0.9, 0.95, 0.97, 0.98, 0.99, 0.995, 0.998)
#: most corrections of the box margin κ by the inter-sample excursion
KAPPA_STEPS = 4
#: the per-orthant invariance LMI: "reduced" (R) of the module notes (the default) or "full" (F)
FORMS = ("reduced", "full")
#: the orthants of ẑ the LMIs are imposed on (module notes, (O)): those holding intervals, or all
ORTHANTS = ("intervals", "all")
#: this program's Clarabel settings: the cliques of the chordal decomposition kept apart (not compacted),
#: which takes fewer interior-point iterations on these LMIs than Clarabel's default
SOLVER_OPTIONS = {"CLARABEL": {"chordal_decomposition_compact": False}}


class CertifiedIntervalProblem:
    """The per-piece invariance design for one plant size and box, compiled once, re-solved per h.

    Deprecated alias: ``CertifiedIntervalDesign``, this class's old name, stays importable for one release.

    Parameters
    ----------
    n, p : int
        Plant dimensions (the predictor has 2n states).
    polytope : Polytope
        𝒳 of (29); ẑ is scaled by its half-widths (a box is expected, any polytope works).
    form : {"reduced", "full"}
        The invariance LMI per orthant: (R) of the module notes (default) or the equivalent (F), kept as
        the cross-check of the tests.
    options : mapping, optional
        The program's solver options (default :data:`SOLVER_OPTIONS`).
    orthants : {"intervals", "all"}
        The orthants of ẑ the program imposes its LMIs on: the 3^n that hold intervals x̲ ≤ x̄ (default,
        with the 2^{2n} as the fallback of :meth:`solve`) or all 2^{2n} (module notes, (O)).

    Examples
    --------
    >>> from ccbook import get_case
    >>> case = get_case("ip-example")
    >>> params = case.parse({"h": 0.3})
    >>> design = case.design(params)
    >>> design.certified, design.checks["per_piece_worst_level"].value <= 1
    (True, True)
    """

    def __init__(
        self, n: int, p: int, polytope: Polytope, *, form: str = "reduced", options=None, orthants="intervals"
    ):
        if polytope.n != n:
            raise InvalidInput("polytope", polytope.b, f"must be a polytope in dimension {n}")
        if form not in FORMS:
            raise InvalidInput("form", form, f"must be one of {FORMS}")
        if orthants not in ORTHANTS:
            raise InvalidInput("orthants", orthants, f"must be one of {ORTHANTS}")
        self.n, self.p, self.polytope, self.form = n, p, polytope, form
        self.options, self.orthant_set, self._complete = options, orthants, None
        self.faces = interval_faces(polytope)
        m, k = 2 * n, self.faces.shape[0]
        reach = np.max(np.abs(polytope.b), axis=0)
        self.T = np.diag(np.concatenate([reach, reach]))  # ζ = T ẑ: the box becomes |ζ| ≤ 1
        self.Tinv = np.linalg.inv(self.T)
        self.orthants = sign_patterns(m) if orthants == "all" else interval_orthants(n)
        count = len(self.orthants)
        par = {f"A{i}": cp.Parameter((m, m), name=f"A{i}") for i in range(count)}
        par.update({f"C{i}": cp.Parameter((m, m), name=f"C{i}") for i in range(count)})
        if form == "full":
            par["Phi"] = cp.Parameter((m, m), name="Phi")
        else:
            par["Psi"] = cp.Parameter((m * m, m), name="Psi")
        par.update(
            Bbar=cp.Parameter((m, p), name="Bbar"),
            calB=cp.Parameter((m, p), name="calB"),
            dk=cp.Parameter((m, 1), name="delta_k"),
            delta=cp.Parameter((m, 1), name="delta"),
            faces2=cp.Parameter((k, m), name="faces^2"),
            kappa2=cp.Parameter(k, nonneg=True, name="kappa^2"),
            u2=cp.Parameter(p, nonneg=True, name="u_max^2"),
            lam=cp.Parameter(nonneg=True, name="lambda"),
        )
        var = {"x": cp.Variable(m, name="x")}
        var.update({f"Y{i}": cp.Variable((m, p), name=f"Y{i}") for i in range(3)})
        var.update({f"U{i}": cp.Variable(m, name=f"U{i}") for i in range(count)})
        lmis = []
        invariance = _invariance if form == "reduced" else _invariance_full
        for i, s in enumerate(self.orthants):
            lmis.append(
                Lmi(f"invariance [{i}]", lambda v, i=i, s=s: invariance(v, i, s), strict=False, positive=True)
            )
            lmis.append(
                Lmi(
                    f"|u| <= u_max on R [{i}]",
                    lambda v, s=s: block([[diag(v["u2"]), _ys(v, s).T], [None, diag(v["x"])]]),
                    strict=False,
                    positive=True,
                )
            )
        lmis.append(
            Lmi(
                "R in shrunk box",
                lambda v: v["faces2"] @ v["x"] - v["kappa2"],
                strict=False,
                elementwise=True,
            )
        )
        self.lmis = lmis
        self.program = LmiProgram(
            "certified interval feedback",
            var,
            par,
            lmis=lmis,
            objective=lambda v: cp.sum(v["x"]),
            options=SOLVER_OPTIONS if options is None else options,
        )

    def parameter_values(self, sampled: SampledPredictor, lam: float, kappa) -> dict:
        """The numpy value of every Parameter (scaled by T) for one predictor, λ and κ.

        Parameters
        ----------
        sampled : SampledPredictor
            The sampled predictor (h, bounds, u_max).
        lam : float
            λ of the search.
        kappa : float or array_like, shape (k,)
            κ per face of the box: the margin left for the inter-sample excursion.

        Returns
        -------
        dict
            Parameter name → value (both forms' Parameters: ``Phi`` of (F) and ``Psi`` of (R)).
        """
        if sampled.n != self.n or sampled.ip.p != self.p:
            raise InvalidInput("sampled", sampled.n, f"must be a predictor with n = {self.n}, p = {self.p}")
        if not 0.0 < lam < 1.0:
            raise InvalidInput("lam", lam, "must lie in (0, 1): the multiplier λ of the S-procedure")
        ip, T, Ti = sampled.ip, self.T, self.Tinv
        values = {}
        for i, s in enumerate(self.orthants):
            Gs = ip.calA1 * s - ip.calA2 * (1.0 - s)
            values[f"A{i}"] = T @ (sampled.Abar + sampled.G @ Gs) @ Ti
            values[f"C{i}"] = T @ (ip.calA0 + Gs) @ Ti
        sign = np.concatenate([-np.ones(self.n), np.ones(self.n)])
        Phi = T @ (sign[:, None] * sampled.Phi) @ Ti
        values.update(
            Phi=Phi,
            Psi=np.einsum("ij,kj->ikj", Phi, Phi).reshape(-1, Phi.shape[1]),
            Bbar=T @ sampled.Bbar,
            calB=T @ ip.calB,
            dk=(T @ sampled.delta_k).reshape(-1, 1),
            delta=(T @ ip.delta).reshape(-1, 1),
            faces2=(self.faces @ Ti) ** 2,
            kappa2=np.asarray(kappa, dtype=float) ** 2,
            u2=sampled.u_max**2,
            lam=float(lam),
        )
        return values

    def _cap(self, kappa) -> float:
        """The largest trace X the shrunk box allows (each x_j ≤ min over faces of κ_i²/r_ij²)."""
        f2 = (self.faces @ self.Tinv) ** 2
        with np.errstate(divide="ignore"):
            top = np.where(f2 > 0, (np.asarray(kappa)[:, None] ** 2) / f2, np.inf).min(axis=0)
        return float(np.sum(top))

    def _search(self, sampled, kappa, solver, lams):
        """The best λ of ``lams`` (sorted) by a bounded unimodal walk from the middle; (λ, Solution) or None.

        Start at the middle value and its upper neighbour, walk in the direction in which trace X grows and
        stop when it falls or the box's cap is reached; if neither start is feasible, try the rest in turn.
        A start that reaches the cap is returned at once (the walk would not leave it).
        """
        lams = sorted(lams)
        cap = self._cap(kappa) * (1.0 - 1e-6)
        tried: dict[int, object] = {}

        def value(j):
            if j not in tried:
                try:
                    tried[j] = self.program.solve(
                        self.parameter_values(sampled, lams[j], kappa), solver=solver
                    )
                except InfeasibleDesign:
                    tried[j] = None
            return -np.inf if tried[j] is None else tried[j].objective

        mid = max(0, (len(lams) - 1) // 2)
        order = [mid, mid + 1] if mid + 1 < len(lams) else [mid]
        best = max(order, key=value)
        if value(best) == -np.inf:
            order = [j for j in range(len(lams)) if j not in tried]
            best = next((j for j in order if value(j) > -np.inf), None)
            if best is None:
                return None
        if value(best) >= cap:
            return lams[best], tried[best]  # the walk below would not move: no solve to choose its direction
        step = 1 if best + 1 < len(lams) and value(best + 1) > value(best - 1 if best > 0 else best) else -1
        j = best
        while value(best) < cap and 0 <= j + step < len(lams) and value(j + step) > value(best):
            j += step
            best = j
        return lams[best], tried[best]

    def solve(
        self, sampled: SampledPredictor, *, solver: str = "CLARABEL", lam: float | None = None
    ) -> Design:
        """Search λ, solve, shrink κ by the inter-sample excursion; returns the checked :class:`Design`.

        Parameters
        ----------
        sampled : SampledPredictor
            Carries h, the disturbance bounds, u_max and the engine's step.
        solver : str
        lam : float, optional
            Use this λ instead of the search over :data:`LAMBDAS`.

        Returns
        -------
        Design

        Raises
        ------
        InfeasibleDesign
            No λ of the list gives a solution (the hint names the knobs).
        """
        lams = LAMBDAS if lam is None else (float(lam),)
        kappa = np.ones(self.faces.shape[0])
        params = {"h": sampled.h}
        found, steps = None, 0
        for steps in range(1, KAPPA_STEPS + 2):
            best = self._search(sampled, kappa, solver, lams if found is None else (found[0],))
            if best is None:
                break
            found = (best[0], best[1], kappa.copy())
            peak = excursion_peak(sampled, self._pieces(sampled, best[1]), self._x(best[1]), faces=self.faces)
            if np.all(peak <= 1.0) or steps > KAPPA_STEPS:
                break
            kappa = np.clip(kappa - np.maximum(peak - 1.0, 0.0) - 1e-3, 0.05, 1.0)
        if found is None:
            raise InfeasibleDesign(
                "certified interval feedback",
                f"no multiplier λ in {lams} gives invariance of ℛ on every piece of (35)",
                params,
                hint="narrow the disturbance bounds (w_lo, w_hi), lower h or raise u_max",
            )
        lam, sol, kappa = found
        design = self._record(sampled, lam, sol, kappa, steps)
        if design.certified or self.orthant_set == "all":
            return design
        return self._all_orthants().solve(sampled, solver=solver, lam=lam if len(lams) == 1 else None)

    def _all_orthants(self) -> CertifiedIntervalProblem:
        """The same program on all 2^{2n} orthants (the fallback of (O)), compiled on first use."""
        if self._complete is None:
            self._complete = CertifiedIntervalProblem(
                self.n, self.p, self.polytope, form=self.form, options=self.options, orthants="all"
            )
        return self._complete

    def _x(self, sol) -> np.ndarray:
        """The diagonal of X in the predictor's own coordinates (X = T⁻¹ X_ζ T⁻¹)."""
        return sol.values["x"] * np.diag(self.Tinv) ** 2

    def _gains(self, sol) -> list[np.ndarray]:
        """K_i = Y_iᵀ X_ζ⁻¹ T in the predictor's coordinates, shape (p, 2n)."""
        return [(sol.values[f"Y{i}"].T / sol.values["x"]) @ self.T for i in range(3)]

    def _pieces(self, sampled, sol):
        return closed_loop_pieces(sampled, dict(zip(("K0", "K1", "K2"), self._gains(sol))))

    def _record(self, sampled, lam, sol, kappa, steps) -> Design:
        x = self._x(sol)
        K0, K1, K2 = self._gains(sol)
        P = np.diag(1.0 / x)
        mats = {"X1": np.diag(x), "P": P, "R": P, "K0": K0, "K1": K1, "K2": K2, "S1": np.zeros_like(K0)}
        checks, facts = invariance_checks(sampled, mats, faces=self.faces, level=1.0)
        scal = {
            "lambda": lam,
            "rho": 1.0,
            "trace_X_scaled": float(np.sum(sol.values["x"])),
            "kappa_steps": steps,
        }
        scal.update({f"kappa{i + 1}": float(v) for i, v in enumerate(kappa)})
        scal.update(facts)
        return sol.to_design(
            "certified interval feedback", "valid", mats, scalars=scal, checks=checks, params={"h": sampled.h}
        )


def interval_orthants(n: int) -> np.ndarray:
    """The orthants of ẑ = (x̲, x̄) ∈ ℝ^{2n} that hold an interval x̲ ≤ x̄: 3^n of the 2^{2n} (notes, (O)).

    Rows of :func:`~ccbook.methods.interval._predictor.sign_patterns` (1 for ẑ_i ≥ 0), in its order,
    without those with x̲_i ≥ 0 > x̄_i for some i.

    Examples
    --------
    >>> interval_orthants(2).shape
    (9, 4)
    """
    patterns = sign_patterns(2 * n)
    empty = np.any((patterns[:, :n] == 1.0) & (patterns[:, n:] == 0.0), axis=1)
    return patterns[~empty]


def _ys(v, s):
    """Y_s = Y0 + S Y1 − (I − S) Y2: K_s = Y_sᵀX⁻¹ is the gain on orthant s."""
    return v["Y0"] + np.diag(s) @ v["Y1"] - np.diag(1.0 - s) @ v["Y2"]


def _columns(v, i, s):
    """(diag x, diag u_s, A_sX + B̄Y_sᵀ, C_sX + ℬY_sᵀ): the blocks (F) and (R) share, on orthant i."""
    X, U = diag(v["x"]), diag(v[f"U{i}"])
    Ys = _ys(v, s)
    return X, U, v[f"A{i}"] @ X + v["Bbar"] @ Ys.T, v[f"C{i}"] @ X + v["calB"] @ Ys.T


def _phi_u_phi(v, i):
    """Φ̃U_sΦ̃ᵀ = reshape(Ψ u_s), shape (m, m): linear in u_s with the Parameter Ψ (module notes)."""
    flat = v["Psi"] @ v[f"U{i}"]
    m = int(round(np.sqrt(flat.shape[0])))
    if isinstance(flat, np.ndarray):
        return flat.reshape(m, m)
    return cp.reshape(flat, (m, m), order="C")


def _invariance(v, i, s):
    """(R) of the module notes on orthant i (sign pattern s), in the scaled coordinates: 13 × 13 for n = 2."""
    m, lam = len(s), v["lam"]
    X, U, AX, CX = _columns(v, i, s)
    return block(
        [
            [lam * X, np.zeros((m, 1)), AX.T, CX.T],
            [None, 1.0 - lam, v["dk"].T, v["delta"].T],
            [None, None, X - _phi_u_phi(v, i), np.zeros((m, m))],
            [None, None, None, U],
        ]
    )


def _invariance_full(v, i, s):
    """(F) of the module docstring on orthant i (sign pattern s), in the scaled coordinates."""
    m, lam = len(s), v["lam"]
    X, U, AX, CX = _columns(v, i, s)
    Z, z = np.zeros((m, m)), np.zeros((m, 1))
    return block(
        [
            [lam * X, z, Z, AX.T, CX.T],
            [None, 1.0 - lam, z.T, v["dk"].T, v["delta"].T],
            [None, None, U, U @ v["Phi"].T, Z],
            [None, None, None, X, Z],
            [None, None, None, None, U],
        ]
    )


CertifiedIntervalDesign = CertifiedIntervalProblem  # deprecated alias (the old name), kept for one release
