"""Lemma 6: the IP-based state feedback (37), its LMIs (38) and the safe set (42), compiled once.

The law is û_k = K0 ẑ_k + K1 ẑ_k⁺ + K2 ẑ_k⁻ + S1 d_k, applied to the sampled predictor (35); with
V(ẑ) = ẑᵀPẑ, P = X1⁻¹ diagonal, the gains are K_i = Y_iᵀ X1⁻¹ and S1 = Y3ᵀ X1⁻¹.

Notes
-----
**Dissipation form** (``form="dissipation"``). For diagonal P, V(ẑ) = V(ẑ⁺) + V(ẑ⁻) and ẑ = ẑ⁺ − ẑ⁻, so the
closed loop is ẑ_{k+1} = M1 ẑ⁺ + M2 ẑ⁻ + S̃1 d_k with M1 = Ā0 + 𝒢𝒜1 + B̄(K0 + K1), M2 = 𝒢𝒜2 − Ā0 + B̄(K2 −
K0), S̃1 = I + B̄S1. The dissipation inequality

    V(ẑ_{k+1}) − (1 − α) V(ẑ_k) ≤ d_kᵀ R0 d_k          for every ẑ_k and every d_k          (D)

follows from one LMI in the independent variables (ẑ⁺, ẑ⁻, d_k): the signs enter through
multipliers T (diagonal, ẑ⁺ ∘ ẑ⁻ = 0: the role of R̃3) and N, N1, N2 ≥ 0 entrywise (ẑ⁺, ẑ⁻ ≥ 0: the
role of R̃1, R̃2, Q̃1, Q̃2). Congruence with diag(X1, X1, X1) and a Schur complement give

    [ −(1−α)X1 + Ñ1   T̃ + Ñ            0      X1(Ā0 + 𝒢𝒜1)ᵀ + (Y0 + Y1)B̄ᵀ ]
    [       ⋆        −(1−α)X1 + Ñ2     0      X1(𝒢𝒜2 − Ā0)ᵀ + (Y2 − Y0)B̄ᵀ ]  ⪯ 0,      (38)
    [       ⋆              ⋆         −R̃0     X1 + Y3 B̄ᵀ                 ]
    [       ⋆              ⋆           ⋆      −X1                         ]

in which (38b)'s rate α sits on the diagonal. The bound R̃0 ⪯ μX1 (μ = ``r0_bound``, a tuning
constant) and d̄ᵀX1⁻¹d̄ ≤ 1 for d̄ = |δ_k| + Φ*(|δ| + |ℬ|(1 − θ)u_max) (the bound on |d_k| at ẑ = 0,
where û = S1 d_k and |S1 d_k| ≤ (1 − θ)u_max by the last LMI) give
d_kᵀR0d_k ≤ μ wherever |d_k| ≤ d̄. With ε = μ the safe set (42) is ℛ = {ẑᵀX1⁻¹ẑ ≤ ρ}, ρ = ε/α, known
before the solve, so the corrected (39) (every interval of ℛ inside 𝒳) and Assumption 5
(|û| ≤ u_max on ℛ, one LMI per orthant) are LMIs too; log det X1 is maximised (43). By (D), ℛ is
invariant at every step with d_kᵀX1⁻¹d_k ≤ 1; the check ``discretisation_budget`` bounds that
quantity over ℛ a priori, and the controller records it at run time.

**Thesis form** (``form="thesis"``): (38a) and (38b) as printed, with the lemma's sign conditions and
R̃0 ⪯ μI; its ε is the printed chain of :mod:`ccbook.methods.interval._safe_set`. The printed (38b) writes
+2min{R̃1, R̃2} where the proof needs −2R̃2 (ẑᵀR2ẑ⁻ = −ẑ⁻ᵀR2ẑ⁻ ≤ 0), and the congruence of (38a)
gives −γX1² (or an I in the last column), not −γI with X1. γ weighs the φ_k, φ̄ slots, which the
workbook form does not have (the discretisation bound is part of d_k), so γ acts on this form only.
"""

from __future__ import annotations

import warnings

import cvxpy as cp
import numpy as np

from ccbook._validation import as_count, as_scalar
from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._program import Lmi, LmiProgram, block, diag
from ccbook.lmi._record import Design
from ccbook.methods.interval._predictor import SampledPredictor, sign_patterns
from ccbook.methods.interval._safe_set import design_record, interval_faces
from ccbook.thesis._lemma6 import printed_lmis, stack

__all__ = ["IntervalFeedbackProblem", "IntervalFeedbackDesign", "interval_faces"]

FORMS = ("dissipation", "thesis")


class IntervalFeedbackProblem:
    """Lemma 6 for one plant size and constraint polytope, compiled once, re-solved per (h, w, α, …).

    Deprecated alias: ``IntervalFeedbackDesign``, this class's old name, stays importable for one release.

    Parameters
    ----------
    n, p : int
        Plant state and input dimensions (the predictor has 2n states).
    polytope : Polytope
        The state constraints 𝒳 = {x : b x ≤ 1} of (29).
    form : {"dissipation", "thesis"}
    theta : float
        Share of u_max granted to the state part of û in Assumption 5 (the rest to S1 d_k).

    Examples
    --------
    >>> from ccbook import IntervalFeedbackProblem, get_case
    >>> case = get_case("ip-example")
    >>> params = case.parse({})
    >>> lemma6 = IntervalFeedbackProblem(2, 1, case.polytope(params))
    >>> design = lemma6.solve(case.sampled(params), params["alpha"], params["r0_bound"])
    >>> design.feasible, design.matrices["X1"].shape
    (True, (4, 4))
    """

    def __init__(self, n: int, p: int, polytope: Polytope, *, form: str = "dissipation", theta: float = 0.9):
        n, p = as_count("n", n), as_count("p", p)
        if form not in FORMS:
            raise InvalidInput("form", form, "must be 'dissipation' or 'thesis'")
        if not isinstance(polytope, Polytope) or polytope.n != n:
            raise InvalidInput("polytope", polytope, f"must be a Polytope in dimension {n}")
        if not 0.0 < (theta := as_scalar("theta", theta)) < 1.0:
            raise InvalidInput("theta", theta, "must lie in (0, 1)")
        self.n, self.p, self.form, self.theta, self.polytope = n, p, form, theta, polytope
        self.faces = interval_faces(polytope)
        m = 2 * n
        par = {
            "Abar": cp.Parameter((m, m), name="Abar"),
            "Bbar": cp.Parameter((m, p), name="Bbar"),
            "GA1": cp.Parameter((m, m), name="GA1"),
            "GA2": cp.Parameter((m, m), name="GA2"),
            "alpha": cp.Parameter(nonneg=True, name="alpha"),
            "mu": cp.Parameter(nonneg=True, name="r0_bound"),
        }
        var = {"x1": cp.Variable(m, name="x1"), "r0": cp.Variable(m, name="r0")}
        var.update({f"Y{i}": cp.Variable((m, p), name=f"Y{i}") for i in range(4)})
        if form == "dissipation":
            par.update(
                dbar=cp.Parameter((m, 1), name="dbar"),
                rho=cp.Parameter(nonneg=True, name="rho"),
                u2=cp.Parameter(p, nonneg=True, name="(theta u_max)^2 / rho"),
                s2=cp.Parameter(p, nonneg=True, name="((1 - theta) u_max)^2"),
            )
            var.update(t=cp.Variable(m, name="t"), N=cp.Variable((m, m), name="N"))
            var.update(N1=cp.Variable((m, m), symmetric=True), N2=cp.Variable((m, m), symmetric=True))
            lmis = self._dissipation_lmis(m, p)
        else:
            par["gamma"] = cp.Parameter(nonneg=True, name="gamma")
            var.update({k: cp.Variable(m, name=k) for k in ("q0", "q1", "q2", "r1", "r2", "r3")})
            lmis = printed_lmis(m)
        self.lmis = lmis
        self.program = LmiProgram(
            f"lemma 6 ({form})", var, par, lmis=lmis, objective=lambda v: cp.sum(cp.log(v["x1"]))
        )

    def _dissipation_lmis(self, m: int, p: int) -> list[Lmi]:
        Z = np.zeros((m, m))

        def decrease(v):
            X1 = diag(v["x1"])
            a, Bb = v["alpha"], v["Bbar"]
            c1 = X1 @ (v["Abar"] + v["GA1"]).T + (v["Y0"] + v["Y1"]) @ Bb.T
            c2 = X1 @ (v["GA2"] - v["Abar"]).T + (v["Y2"] - v["Y0"]) @ Bb.T
            c3 = X1 + v["Y3"] @ Bb.T
            return block(
                [
                    [-(1 - a) * X1 + v["N1"], diag(v["t"]) + v["N"], Z, c1],
                    [None, -(1 - a) * X1 + v["N2"], Z, c2],
                    [None, None, -diag(v["r0"]), c3],
                    [None, None, None, -X1],
                ]
            )

        lmis = [
            Lmi("(38) decrease", decrease, strict=False),
            Lmi(
                "multipliers >= 0",
                lambda v: -stack(v["N"], v["N1"], v["N2"]),
                strict=False,
                elementwise=True,
            ),
            Lmi(
                "0 <= R0~ <= mu X1",
                lambda v: stack(-v["r0"], v["r0"] - v["mu"] * v["x1"]),
                strict=False,
                elementwise=True,
            ),
            Lmi(
                "dbar in E(X1^-1)",
                lambda v: block([[1.0, v["dbar"].T], [None, diag(v["x1"])]]),
                strict=False,
                positive=True,
            ),
            Lmi(
                "(39) R in X",
                lambda v: v["rho"] * (self.faces**2 @ v["x1"]) - 1.0,
                strict=False,
                elementwise=True,
            ),
        ]
        for idx, s in enumerate(sign_patterns(m)):
            for j in range(p):
                lmis.append(
                    Lmi(
                        f"Assumption 5 [{idx}, {j}]",
                        lambda v, s=s, j=j: block([[v["u2"][j], _ys(v, s, j).T], [None, diag(v["x1"])]]),
                        strict=False,
                        positive=True,
                    )
                )
        for j in range(p):
            lmis.append(
                Lmi(
                    f"|S1 delta_k| [{j}]",
                    lambda v, j=j: block([[v["s2"][j], v["Y3"][:, j : j + 1].T], [None, diag(v["x1"])]]),
                    strict=False,
                    positive=True,
                )
            )
        return lmis

    def parameter_values(self, sampled: SampledPredictor, alpha, r0_bound, *, gamma=1e2) -> dict:
        """The numpy values of every Parameter for one setting (used by :meth:`solve` and re-checks).

        Parameters
        ----------
        sampled : SampledPredictor
            The sampled predictor (h, bounds, u_max).
        alpha, r0_bound, gamma : float
            As in :meth:`solve`.

        Returns
        -------
        dict
            Parameter name → value.
        """
        if sampled.n != self.n or sampled.ip.p != self.p:
            raise InvalidInput("sampled", sampled.n, f"must be a predictor with n = {self.n}, p = {self.p}")
        alpha = float(alpha)
        if self.form == "dissipation" and not 0.0 < alpha < 1.0:
            raise InvalidInput("alpha", alpha, "must lie in (0, 1): V(ẑ⁺) ≤ (1 − α)V(ẑ) + … needs 1 − α ≥ 0")
        if not alpha > 0:
            raise InvalidInput("alpha", alpha, "must be positive")
        for name, val in (("gamma", gamma), ("r0_bound", r0_bound)):
            if not float(val) > 0:
                raise InvalidInput(name, val, "must be positive")
        values = {
            "Abar": sampled.Abar,
            "Bbar": sampled.Bbar,
            "GA1": sampled.GA1,
            "GA2": sampled.GA2,
            "alpha": alpha,
            "mu": float(r0_bound),
        }
        if self.form == "thesis":
            values["gamma"] = float(gamma)
        else:
            rho = float(r0_bound) / alpha
            values.update(
                dbar=_d_at_origin(sampled, (1 - self.theta) * sampled.u_max).reshape(-1, 1),
                rho=rho,
                u2=(self.theta * sampled.u_max) ** 2 / rho,
                s2=((1 - self.theta) * sampled.u_max) ** 2,
            )
        return values

    def solve(
        self, sampled: SampledPredictor, alpha, r0_bound, *, gamma=1e2, solver: str = "CLARABEL"
    ) -> Design:
        """Solve Lemma 6 for one sampled predictor and tuning; returns the checked :class:`Design`.

        Parameters
        ----------
        sampled : SampledPredictor
            Carries h, the disturbance bounds and u_max.
        alpha : float
            Decrease rate per step, in (0, 1) for the workbook form.
        r0_bound : float
            μ of R̃0 ⪯ μX1 (workbook form) or R̃0 ⪯ μI (thesis form).
        gamma : float
            Weight of φ_k, φ̄ in the printed (38a) (thesis form only).

        solver : str
            The cvxpy solver.

        Returns
        -------
        Design

        Raises
        ------
        InvalidInput
            α outside (0, 1) (workbook form), non-positive γ or r0_bound, a predictor of the wrong size.
        InfeasibleDesign
            The LMIs have no solution (or the solver fails); the hint says which knob to turn.
        """
        values = self.parameter_values(sampled, alpha, r0_bound, gamma=gamma)
        params = {"h": sampled.h, "alpha": float(alpha), "r0_bound": float(r0_bound)}
        if self.form == "thesis":
            params["gamma"] = float(gamma)
        try:
            sol = self.program.solve(values, solver=solver)
        except InfeasibleDesign as exc:
            raise InfeasibleDesign(
                f"lemma 6 ({self.form})",
                exc.reason,
                params,
                status=exc.status,
                hint="the feasible (alpha, r0_bound) window is narrow and moves with h: try "
                "IntervalFeedbackProblem.tune",
            ) from None
        return design_record(self, sampled, sol, values=values, params=params, solver=solver)

    def tune(self, sampled: SampledPredictor, alphas=None, r0_bounds=None, *, gamma=1e2, solver="CLARABEL"):
        """Solve on a grid of (α, r0_bound) and return the best feasible design.

        "Best" is the certified design with the smallest discretisation-budget value (the most margin
        for φ̄_k), else the feasible one with the smallest such value. Raises ``InfeasibleDesign`` when
        no grid point is feasible.

        Parameters
        ----------
        sampled : SampledPredictor
            The sampled predictor.
        alphas, r0_bounds : sequence of float, optional
            The grid (defaults: the module's).
        gamma : float
            As in :meth:`solve`.
        solver : str
            The cvxpy solver.

        Returns
        -------
        Design
        """
        alphas = np.array([0.005, 0.01, 0.02, 0.03, 0.05]) if alphas is None else np.asarray(alphas, float)
        r0_bounds = np.geomspace(5.0, 640.0, 8) if r0_bounds is None else np.asarray(r0_bounds, float)
        found = []
        with warnings.catch_warnings():
            # grid points at the edge of feasibility make cvxpy warn "inaccurate"; they are refused anyway
            warnings.filterwarnings("ignore", message="Solution may be inaccurate", category=UserWarning)
            for a in alphas:
                for mu in r0_bounds:
                    try:
                        found.append(self.solve(sampled, a, mu, gamma=gamma, solver=solver))
                    except InfeasibleDesign:
                        continue
        if not found:
            raise InfeasibleDesign(
                f"lemma 6 ({self.form})",
                f"no feasible point on the {alphas.size} × {r0_bounds.size} grid of (alpha, r0_bound)",
                {"h": sampled.h},
                hint="widen the grid",
            )
        return min(found, key=lambda d: (not d.certified, d.scalars.get("budget", np.inf)))


def _d_at_origin(sampled: SampledPredictor, u_bound) -> np.ndarray:
    """Entrywise bound of |d_k| at ẑ_k = 0 when |u_k| ≤ u_bound: |δ_k| + Φ*(|δ| + |ℬ| u_bound)."""
    ip = sampled.ip
    return np.abs(sampled.delta_k) + sampled.Phi @ (np.abs(ip.delta) + np.abs(ip.calB) @ u_bound)


def _ys(v, s, j):
    """Column j of Y_s = Y0 + S Y1 − (I − S) Y2: K_s = Y_sᵀ X1⁻¹ is the gain on orthant s."""
    col = slice(j, j + 1)
    return v["Y0"][:, col] + np.diag(s) @ v["Y1"][:, col] - np.diag(1.0 - s) @ v["Y2"][:, col]


IntervalFeedbackDesign = IntervalFeedbackProblem  # deprecated alias (the old name), kept for one release
