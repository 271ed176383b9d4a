"""Chapter 5, Lemma 7: the saturated feedback u = σ(Kx), its safe set ℰ(R) and switching set ℰ(P).

The plant is the LPV system (67), ẋ = (A0 + Σ_j α_j(x) A_j) x + B u + D w with |w| ≤ w_max, on a
box where the polytopic description holds (Assumption 6, :mod:`ccbook.core._lpv`). The design is compiled
once; every slider quantity (the vertices, u_max², δ, γ, γ/w_max², γ/c, the box, x0) is a Parameter.

Notes
-----
With φ = σ(Kx) − Kx, V = ln(1/(1 − xᵀRx)) and S_e = 1/(1 − xᵀRx), (82) reads
V̇ = 2 S_e xᵀR[(A0 + Ã + BK)x + Bφ + Dw]. Add the S-procedure terms γ S_e(1 − wᵀQ_w w) ≥ 0 (with
Q_w = I/w_max², so that wᵀQ_w w ≤ 1) and −2 S_e φᵀΔ⁻¹[φ + (K − G0)x] ≥ 0 (Lemma 3, valid where
G0 x ∈ 𝒰), and γ S_e(xᵀPx − xᵀPx). Then V̇ ≤ γ S_e(1 − xᵀPx) + S_e ηᵀΣη, η = (x, φ, w), with

    Σ = [ He{R(A + BK)} + γP    RB − (K − G0)ᵀΔ⁻¹    RD    ]
        [        ⋆                   −2Δ⁻¹            0     ]
        [        ⋆                     ⋆            −γQ_w   ].

Congruence with T = diag(X1, Δ, I), X1 = R⁻¹, Y = K X1, Z = G0 X1, and M ⪰ γ X1 P X1 gives

    (70a)  [ He{A X1 + BY} + M    BΔ − Yᵀ + Zᵀ    D     ]
           [        ⋆                −2Δ           0     ]  ≺ 0     for every vertex A = A0 + A_j,
           [        ⋆                 ⋆          −γQ_w   ]

because the (1, 3) block is X1·R·D = D (the thesis prints X1·D: its proof writes D for RD in (82)),
and (70a) is affine in A, so it holds for every convex mix Ã when it holds at the vertices. The
thesis instead writes one LMI with A_ψ = A0 + A_max I; ‖Ã‖ ≤ A_max does not give
xᵀRÃx ≤ A_max xᵀRx, so that form (``form="thesis"``, kept with its X1·D; its He{X1A_ψ} is read
as He{A_ψX1}, which the same congruence gives) is not a certificate.
(70b) [X1, Z_iᵀ; Z_i, ū_i²] ⪰ 0 puts ℰ(R) inside {|G0_i x| ≤ ū_i}; (70c) [M, γX1; γX1, γX2] ≻ 0
is M ⪰ γ X1 X2⁻¹ X1; (70e) b_j X1 b_jᵀ ≤ 1 puts ℰ(R) inside the constraints. The box faces
X1_ii ≤ x̄_i² keep ℰ(R) where the polytopic description holds.

Maximising log det X1 fixes ℰ(R) but not X2 (its value is arbitrary inside (70c)–(70d)). The thesis's
printed P equals 2R; the workbook fixes P = c·R with c = ``p_ratio`` > 1 (so X2 = X1/c ≺ X1, (70d)),
which makes the switching set reproducible and turns (70c) into [M, γX1; γX1, (γ/c)X1] ≻ 0.

Two hypotheses of Theorem 3 beyond (70): x(0) ∈ ℰ(R) − ℰ(R_s), i.e. the ball of radius ε around x(0)
inside ℰ(R), is the LMI [X1, x0, εI; ⋆, 1 − λ, 0; ⋆, ⋆, λI] ⪰ 0 with λ ≥ 0 (S-procedure; ε = 0 gives
x0 ∈ ℰ(R)); and Lemma 8 analyses the hold u = Kx(t_k), so the law actually applied, σ(Kx(t_k)), is
covered when |K_i x| ≤ u_max,i on ℰ(R): [X1, Y_iᵀ; Y_i, u_max,i²] ⪰ 0 (``input_bound``), which makes
σ(Kx(t_k)) = Kx(t_k) for every x(t_k) in ℰ(R).
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook._validation import as_array, as_count, as_matrix, as_positive, as_square, as_vector
from ccbook.core._intervals import require_metzler
from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._conditions import contains_ball, contains_point, inside_polytope, sector_region
from ccbook.lmi._program import Lmi, LmiProgram, block, diag, diagonal, he
from ccbook.lmi._record import Design
from ccbook.methods.sampled._safe_set import lemma7_checks
from ccbook.sim.plants import require_controllable

__all__ = ["FORMS", "Lemma7Problem", "Lemma7Design"]

FORMS = ("valid", "thesis")


class Lemma7Problem:
    """Lemma 7 compiled once: max log det X1 subject to (70a)–(70e) and x0 ∈ ℰ(R).

    Deprecated alias: ``Lemma7Design``, this class's old name, stays importable for one release.

    Parameters
    ----------
    A0 : array_like, shape (n, n)
        The Metzler part of Assumption 6; (A0, B) must be controllable (Assumption 7).
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
    polytope : Polytope
        The state constraints (65).
    vertices : int
        Number N of matrices the decrease LMI is imposed at: the vertices A0 + A_j (valid), or one,
        A0 + A_max I (the thesis's shift).
    form : {"valid", "thesis"}
    margin : float
        Margin of the strict LMIs (see :mod:`ccbook.lmi._program`).
    input_bound : bool
        Impose |Kx| ≤ u_max on ℰ(R) (module notes), so that Lemma 8 covers the saturated hold.
    x0_ball : bool
        Replace x0 ∈ ℰ(R) by the ball of radius ``solve(x0_ball=ε)`` around x0 inside ℰ(R).

    Examples
    --------
    The example of section 5.4 on the box 0.65·(2, 1) (four vertices), w_max = 0.3:

    >>> from ccbook import EtExamplePlant, Lemma7Problem, Polytope, et_example_lpv
    >>> A0, B, D = EtExamplePlant.A0, EtExamplePlant.B, EtExamplePlant.D
    >>> lemma7 = Lemma7Problem(A0, B, D, polytope=Polytope.box([2.0, 1.0]), vertices=4)
    >>> verts = et_example_lpv((1.3, 0.65)).vertex_systems()
    >>> design = lemma7.solve(
    ...     verts, 2.0, 0.3, gamma=0.3, delta=0.4486, p_ratio=1.5, x_bar=(1.3, 0.65), x0=(-1.2, 0.45)
    ... )
    >>> design.feasible, design.failures()  # |Kx| ≤ u_max on ℰ(R) is not imposed here
    (True, ['hold_unsaturated'])
    """

    name = "Lemma 7"

    def __init__(
        self,
        A0,
        B,
        D,
        *,
        polytope: Polytope,
        vertices: int,
        form: str = "valid",
        margin=1e-6,
        input_bound: bool = False,
        x0_ball: bool = False,
    ):
        if form not in FORMS:
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.A0 = require_metzler("A0", as_square("A0", A0))
        n = self.A0.shape[0]
        self.B = as_matrix("B", B, (n, None))
        self.D = as_matrix("D", D, (n, None))
        require_controllable(self.A0, self.B, "(A0, B)")
        if not isinstance(polytope, Polytope) or polytope.n != n:
            raise InvalidInput("polytope", polytope, f"must be a Polytope in dimension {n}")
        self.polytope, self.form, self.input_bound = polytope, form, bool(input_bound)
        self.x0_ball = bool(x0_ball)
        self.count = as_count("vertices", vertices, 1, 2**10)
        p, q = self.B.shape[1], self.D.shape[1]
        var = {
            "X1": cp.Variable((n, n), symmetric=True, name="X1"),
            "Y": cp.Variable((p, n), name="Y"),
            "Z": cp.Variable((p, n), name="Z"),
            "M": cp.Variable((n, n), symmetric=True, name="M"),
        }
        if self.x0_ball:
            var["lx"] = cp.Variable(name="lambda_x0")
        par = {f"A{j}": cp.Parameter((n, n), name=f"A{j}") for j in range(self.count)}
        par.update(
            u2=cp.Parameter(p, pos=True, name="u_max^2"),
            delta=cp.Parameter(p, pos=True, name="delta"),
            gamma=cp.Parameter(pos=True, name="gamma"),
            gq=cp.Parameter(pos=True, name="gamma/w_max^2"),
            gc=cp.Parameter(pos=True, name="gamma/c"),
            box2=cp.Parameter(n, pos=True, name="x_bar^2"),
            x0=cp.Parameter((n, 1), name="x0"),
        )
        if self.x0_ball:
            par["ball"] = cp.Parameter(nonneg=True, name="x0 ball radius")
        self.lmis = self._lmis(n, p, q)
        self.program = LmiProgram(
            self.name, var, par, lmis=self.lmis, objective=lambda v: cp.log_det(v["X1"]), margin=margin
        )

    def _lmis(self, n: int, p: int, q: int) -> list[Lmi]:
        B, D, b = self.B, self.D, self.polytope.b

        def decrease(j):
            def build(v):
                X1, Y, Z = v["X1"], v["Y"], v["Z"]
                d13 = X1 @ D if self.form == "thesis" else D
                return block(
                    [
                        [he(v[f"A{j}"] @ X1 + B @ Y) + v["M"], B @ diag(v["delta"]) - Y.T + Z.T, d13],
                        [None, -2 * diag(v["delta"]), np.zeros((p, q))],
                        [None, None, -v["gq"] * np.eye(q)],
                    ]
                )

            return build

        tag = "" if self.count == 1 else "[{}]"
        lmis = [Lmi("(70a)" + tag.format(j), decrease(j)) for j in range(self.count)]
        lmis += sector_region(p, label="(70b)")
        lmis += [
            Lmi(
                "(70c)",
                lambda v: block([[v["M"], v["gamma"] * v["X1"]], [None, v["gc"] * v["X1"]]]),
                positive=True,
            ),
            Lmi("X1 ≻ 0", lambda v: v["X1"], positive=True),
            *inside_polytope(b, label="(70e)"),
            Lmi("box", lambda v: diagonal(v["X1"]) - v["box2"], strict=False, elementwise=True),
        ]
        lmis.append(contains_ball() if self.x0_ball else contains_point("x0", label="x0"))
        if self.input_bound:
            lmis += sector_region(p, Z="Y", label="|Kx| ≤ u_max")
        return lmis

    def solve(
        self,
        vertices,
        u_max,
        w_max: float,
        *,
        gamma: float,
        delta,
        p_ratio: float,
        x_bar,
        x0,
        solver: str = "CLARABEL",
        x0_ball: float = 0.0,
    ) -> Design:
        """Solve for one setting and return the re-checked design.

        Parameters
        ----------
        vertices : array_like, shape (N, n, n)
            The matrices the decrease LMI is imposed at: A0 + A_j (valid form) or [A0 + A_max I].
        u_max : float or array_like (p,)
        w_max : float
            |w| ≤ w_max, so Q_w = I / w_max².
        gamma, delta : float, float or (p,)
            The fixed constants γ and δ (they multiply decision variables).
        p_ratio : float
            c > 1 in P = c R.
        x_bar : array_like (n,)
            Box on which the polytopic description holds; ℰ(R) is kept inside it.
        x0 : array_like (n,)
            Initial state, required in ℰ(R).
        x0_ball : float
            Radius ε ≥ 0 of the ball around x0 required inside ℰ(R) (x0 ∈ ℰ(R) − ℰ(R_s)); only for a
            design built with ``x0_ball=True`` (otherwise the LMI is x0 ∈ ℰ(R)).

        solver : str
            The cvxpy solver.

        Returns
        -------
        Design

        Raises
        ------
        InvalidInput
            For non-positive or non-finite constants, wrong shapes.
        InfeasibleDesign
            Naming Lemma 7 when no ℰ(R) satisfies the LMIs.
        """
        n, p = self.B.shape
        mats = np.asarray(vertices, dtype=float)
        if mats.shape != (self.count, n, n) or not np.all(np.isfinite(mats)):
            raise InvalidInput("vertices", vertices, f"must have shape ({self.count}, {n}, {n})")
        lim = _positive_vector("u_max", u_max, p)
        dlt = _positive_vector("delta", delta, p)
        w_max = as_positive("w_max", w_max)
        gamma = as_positive("gamma", gamma)
        p_ratio = as_positive("p_ratio", p_ratio)
        if p_ratio <= 1.0:
            raise InvalidInput("p_ratio", p_ratio, "must exceed 1 (P = c R with X2 = X1/c ≺ X1, (70d))")
        box = _positive_vector("x_bar", x_bar, n)
        x0 = as_vector("x0", x0, n)
        values = {f"A{j}": mats[j] for j in range(self.count)}
        values.update(
            u2=lim**2,
            delta=dlt,
            gamma=gamma,
            gq=gamma / w_max**2,
            gc=gamma / p_ratio,
            box2=box**2,
            x0=x0.reshape(n, 1),
        )
        if self.x0_ball:
            values["ball"] = float(x0_ball)
        elif x0_ball:
            raise InvalidInput("x0_ball", x0_ball, "needs a design built with x0_ball=True")
        params = {
            "u_max": lim.tolist(),
            "w_max": w_max,
            "gamma": gamma,
            "delta": dlt.tolist(),
            "p_ratio": p_ratio,
            "x0_ball": float(x0_ball),
        }
        sol = self.program.solve(
            values,
            solver,
            params=params,
            hint="lower w_max, shrink the scheduling box, or tune gamma and delta",
        )
        return self._design(sol, lim, box, x0=x0, p_ratio=p_ratio, params=params, solver=solver)

    def _design(self, sol, lim, box, *, x0, p_ratio, params, solver) -> Design:
        X1 = 0.5 * (sol.values["X1"] + sol.values["X1"].T)
        R = np.linalg.inv(X1)
        R = 0.5 * (R + R.T)
        K = sol.values["Y"] @ R
        G0 = sol.values["Z"] @ R
        P = p_ratio * R
        safe = Ellipsoid(R)
        checks = lemma7_checks(self.polytope, R, X1, K=K, G0=G0, P=P, lim=lim, box=box, x0=x0)
        return sol.to_design(
            self.name,
            self.form,
            {"R": R, "P": P, "K": K, "G0": G0, "X1": X1, "X2": X1 / p_ratio, "Y": sol.values["Y"]},
            scalars={"log_det_X1": float(np.linalg.slogdet(X1)[1]), "volume": safe.volume()},
            checks=checks,
            params=params,
        )


def _positive_vector(name: str, value, size: int) -> np.ndarray:
    arr = as_array(name, value)
    if arr.size == 1:
        arr = np.full(size, float(arr.reshape(-1)[0]))
    arr = as_vector(name, arr, size)
    if np.any(arr <= 0):
        raise InvalidInput(name, value, "must be positive")
    return arr


Lemma7Design = Lemma7Problem  # deprecated alias (the old name), kept for one release
