"""The generalized sector condition (Lemma 3) and the largest invariant ellipsoid under saturation.

For ẋ = A x + B σ(K x) the classical design enlarges an ellipsoid ℰ(R) that is contractively
invariant although the input saturates inside it. It is the saturation part of the thesis's
Lemma 5 with nothing else: no integral state, no disturbance, no uncertainty.

Notes
-----
Write σ(Kx) = Kx + φ(Kx). Lemma 3 with ᾱ = Kx and β̄ = (K − G0)x states that
φᵀΔ[φ + (K − G0)x] ≤ 0 wherever G0 x ∈ 𝒰. With V = xᵀRx the S-procedure gives
V̇ − 2φᵀΔ[φ + (K − G0)x] < 0, i.e.

    [ He{R(A + BK)}       RB − (K − G0)ᵀΔ ]
    [       ⋆                  −2Δ        ]  ≺ 0.

Congruence with diag(W, S), W = R⁻¹, S = Δ⁻¹, Y = KW, Z = G0 W gives the LMI in (W, Y, Z, S)

    decrease:    [ He{AW + BY}   BS − (Y − Z)ᵀ ;  ⋆   −2S ] ≺ 0,
    saturation:  [ W   Z_jᵀ ;  Z_j   u_max,j² ] ⪰ 0      (ℰ(R) ⊂ {|G0_j x| ≤ u_max,j}, cf. (23b)),
    constraints: b_i W b_iᵀ ≤ 1                           (ℰ(R) ⊂ 𝒫, cf. (23c)),
    through x0:  [ 1   x0ᵀ ;  x0   W ] ⪰ 0                (x0 ∈ ℰ(R)),

and the safe set is enlarged by maximising log det W (cf. (24)).
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook._validation import as_bound, as_matrix, as_square, as_vector
from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._conditions import contains_point, inside_polytope, sector_region
from ccbook.lmi._program import Lmi, LmiProgram, block, diag, he
from ccbook.lmi._record import Check, Design
from ccbook.sim.plants import require_controllable

__all__ = ["SaturationProblem", "SaturationDesign"]


class SaturationProblem:
    """The max-log-det invariant-ellipsoid design for ẋ = Ax + Bσ(Kx), compiled once.

    Deprecated alias: ``SaturationDesign``, this class's old name, stays importable for one release.

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, p)
        (A, B) must be controllable.
    polytope : Polytope, optional
        State constraints 𝒫 = {x : b x ≤ 1}; without them the ellipsoid may be unbounded.
    through_x0 : bool
        Require the given initial state to lie in ℰ(R).
    margin : float
        Margin of the strict decrease LMI (see :mod:`ccbook.lmi._program`).

    Notes
    -----
    u_max² and x0 are cvxpy Parameters: :meth:`solve` with new values re-solves without rebuilding.

    Examples
    --------
    The normalised inverted pendulum of case ``saturation-demo``, |u| ≤ 1, in the box |x_i| ≤ 2:

    >>> import numpy as np
    >>> from ccbook import Polytope, SaturationProblem
    >>> A, B = np.array([[0.0, 1.0], [1.0, 0.0]]), np.array([[0.0], [1.0]])
    >>> design = SaturationProblem(A, B, Polytope.box([2.0, 2.0])).solve(1.0, [0.5, 0.0])
    >>> design.certified, design.matrices["K"].shape
    (True, (1, 2))
    """

    name = "saturation-demo"

    def __init__(
        self, A, B, polytope: Polytope | None = None, *, through_x0: bool = True, margin: float = 1e-6
    ):
        self.A = as_square("A", A)
        n = self.A.shape[0]
        self.B = as_matrix("B", B, (n, None))
        if self.B.shape[1] == 0:
            raise InvalidInput("B", B, f"must have at least one column (shape ({n}, p) with p ≥ 1)")
        require_controllable(self.A, self.B)
        p = self.B.shape[1]
        if polytope is not None and (not isinstance(polytope, Polytope) or polytope.n != n):
            raise InvalidInput("polytope", polytope, f"must be a Polytope in dimension {n}")
        self.polytope = polytope
        self.through_x0 = through_x0
        var = {
            "W": cp.Variable((n, n), symmetric=True, name="W"),
            "Y": cp.Variable((p, n), name="Y"),
            "Z": cp.Variable((p, n), name="Z"),
            "s": cp.Variable(p, name="s"),
        }
        par = {"u2": cp.Parameter(p, nonneg=True, name="u_max^2")}
        if through_x0:
            par["x0"] = cp.Parameter((n, 1), name="x0")
        self.lmis = self._lmis(n, p)
        self.program = LmiProgram(
            self.name, var, par, lmis=self.lmis, objective=lambda v: cp.log_det(v["W"]), margin=margin
        )

    def _lmis(self, n: int, p: int) -> list[Lmi]:
        A, B = self.A, self.B
        lmis = [
            Lmi(
                "decrease",
                lambda v: block(
                    [
                        [he(A @ v["W"] + B @ v["Y"]), B @ diag(v["s"]) - (v["Y"] - v["Z"]).T],
                        [None, -2 * diag(v["s"])],
                    ]
                ),
            )
        ]
        lmis += sector_region(p, X="W", label="saturation")
        if self.polytope is not None:
            lmis += inside_polytope(self.polytope.b, X="W", label="constraint")
        if self.through_x0:
            lmis.append(contains_point("x0", X="W", label="x0"))
        return lmis

    def solve(self, u_max, x0=None, solver: str = "CLARABEL") -> Design:
        """Solve for the given actuator limit (and initial state) and return the checked design.

        Parameters
        ----------
        u_max : float or array_like, shape (p,)
        x0 : array_like, shape (n,)
            Required when the design was built with ``through_x0=True``.
        solver : str

        Returns
        -------
        Design
            K, R and the checks of the invariance theorem.

        Raises
        ------
        InvalidInput
            Non-positive or non-finite u_max, a wrong x0.
        InfeasibleDesign
            No invariant ellipsoid (through x0) exists for this u_max, or the solver failed.
        """
        n, p = self.B.shape
        lim = as_bound("u_max", u_max, p)
        values = {"u2": lim**2}
        params = {"u_max": lim.tolist()}
        if self.through_x0:
            if x0 is None:
                raise InvalidInput("x0", x0, "is required: the design was built through x0")
            x0 = as_vector("x0", x0, n)
            values["x0"] = x0.reshape(n, 1)
            params["x0"] = x0.tolist()
        sol = self.program.solve(
            values,
            solver,
            params=params,
            hint="u_max is too small to hold an invariant ellipsoid through x0: raise u_max "
            "or move x0 towards the origin",
        )
        return self._design(sol, lim, x0, params=params, solver=solver)

    def _design(self, sol, lim, x0, *, params, solver) -> Design:
        W = sol.values["W"]
        R = np.linalg.inv(0.5 * (W + W.T))
        K = sol.values["Y"] @ R
        G0 = sol.values["Z"] @ R
        safe = Ellipsoid(R)
        checks = {}
        sector = np.sqrt(np.einsum("ij,jk,ik->i", G0, W, G0)) / lim
        checks["sector_region"] = Check(
            "sector_region",
            bool(np.all(sector <= 1.0)),
            float(np.max(sector)),
            "max_j |G0_j x| / u_max,j over ℰ(R) ≤ 1: Lemma 3 applies in the whole safe set",
        )
        if x0 is not None:
            lev = safe.level(x0)
            checks["x0_in_safe_set"] = Check("x0_in_safe_set", lev <= 1.0, lev, "x0ᵀ R x0 ≤ 1")
        if self.polytope is not None:
            worst = float(np.max(self.polytope.ellipsoid_margins(safe)))
            checks["safe_set_in_constraints"] = Check(
                "safe_set_in_constraints", worst <= 1.0, worst, "max_i b_i x over ℰ(R) ≤ 1"
            )
        return sol.to_design(
            self.name,
            "classical",
            {"R": R, "K": K, "G0": G0, "W": W, "Delta": np.diag(1.0 / sol.values["s"])},
            scalars={"log_det_W": float(np.linalg.slogdet(W)[1]), "volume": safe.volume()},
            checks=checks,
            params=params,
        )


SaturationDesign = SaturationProblem  # deprecated alias (the old name), kept for one release
