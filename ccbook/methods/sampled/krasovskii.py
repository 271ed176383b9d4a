"""Lyapunov–Krasovskii LMIs of a sampled (input-delay) loop by the descriptor method: Lemmas 8 and 9.

A sampled state feedback u(t) = K x(t_k), t ∈ [t_k, t_{k+1}), t_{k+1} − t_k ≤ h, is the delayed
feedback u = K x(t − τ(t)) with τ(t) = t − t_k ∈ [0, h] (thesis reference [64], Fridman's input-delay
approach). Both lemmas of chapter 5 use that model: Lemma 8 with the Lemma 7 gain held for at most
h_min, Lemma 9 to design K2 for a period h̄.

Notes
-----
Take, as (86) and (89),

    V = xᵀPx + ∫_{t−h}^t e^{2κ(s−t)} xᵀSx ds + h ∫_{−h}^0 ∫_{t+θ}^t e^{2κ(s−t)} ẋᵀRẋ ds dθ.

Along ẋ = A x + B K x_τ + D w (x_τ = x(t − τ), x_h = x(t − h), A any vertex of the LPV plant),

    V̇ + 2κV ≤ 2xᵀPẋ + 2κ xᵀPx + xᵀSx − e^{−2κh} x_hᵀ S x_h + h² ẋᵀRẋ − h e^{−2κh} ∫_{t−h}^t ẋᵀRẋ ds.

Split the integral at t − τ, apply Jensen's inequality to each piece and the reciprocally convex bound
(valid when [R, S12; ⋆, R] ⪰ 0): h ∫ ẋᵀRẋ ≥ [v1; v2]ᵀ[R, S12; ⋆, R][v1; v2], v1 = x − x_τ,
v2 = x_τ − x_h. Add the descriptor identity 0 = 2[xᵀP2ᵀ + ẋᵀP3ᵀ][A x + BK x_τ + D w − ẋ]. With
ξ = (x, ẋ, x_τ, x_h, w) and E = e^{−2κh}, V̇ + 2κV − γ wᵀw ≤ ξᵀΦξ, where

    Φ = [ 2κP + S − ER + He{P2ᵀA}   P − P2ᵀ + AᵀP3   E(R − S12) + P2ᵀBK   E S12        P2ᵀD ]
        [          ⋆                 −He{P3} + h²R        P3ᵀBK            0           P3ᵀD ]
        [          ⋆                       ⋆          −E(2R − He{S12})   E(R − S12)     0   ]
        [          ⋆                       ⋆                 ⋆           −E(S + R)      0   ]
        [          ⋆                       ⋆                 ⋆               ⋆        −γI   ].

Φ ⪯ 0 gives V̇ + 2κV ≤ γ|w|², hence xᵀPx ≤ V → γ w_max²/(2κ): the loop is ISS and x converges to
ℰ(P_c) with P_c = 2κ/(γ w_max²) P. Lemma 8 is this LMI with P = R and K fixed (an LMI in P2, P3, S,
R, S12). For the design (Lemma 9), take P3 = εP2, X = P2⁻¹ and multiply by diag(X, X, X, X, I) from
the right and its transpose from the left: with P̄ = XᵀPX, S̄ = XᵀSX, R̄ = XᵀRX, S̄12 = XᵀS12X and
Y = K2 X,

    Ψ = [ He{AX} + 2κP̄ + S̄ − ER̄   P̄ − X + εXᵀAᵀ   E(R̄ − S̄12) + BY   E S̄12       D  ]
        [         ⋆                 −εHe{X} + h²R̄       εBY             0          εD  ]
        [         ⋆                       ⋆       −E(2R̄ − He{S̄12})  E(R̄ − S̄12)   0   ]  ⪯ 0,
        [         ⋆                       ⋆                ⋆          −E(S̄ + R̄)    0   ]
        [         ⋆                       ⋆                ⋆              ⋆       −γI  ]

K2 = Y X⁻¹ and P_c = 2κ2/(γ3 w_max²) X⁻ᵀP̄X⁻¹. (80), X2⁻¹ ⪯ P_c, is Xᵀ X2⁻¹ X ⪯ (2κ2/(γ3 w²)) P̄,
i.e. the LMI [cP̄, Xᵀ; X, X2] ⪰ 0 once X2 is fixed by Lemma 7. The thesis's (79) has only three
state blocks (x, ẋ, x(t_k)): it is the constant-delay result, with x(t − h) read as x(t_k), and it
also drops 2κ2P1 + S in ψ11 for 2κ2S; ``form="thesis"`` keeps it as printed (with (72) likewise).

Every LMI here is strict and solved as a feasibility problem with a margin variable
(``LmiProgram(..., maximize_margin=True)``): maximise t ≤ 1 subject to each G ⪯ −tI, and accept only
t ≥ ``T_MIN`` with every G re-checked with numpy (:func:`margin_test`). The compiled programs pass
:data:`OPTIONS` to Clarabel.
"""

from __future__ import annotations

from collections.abc import Callable
from types import MappingProxyType

import numpy as np

from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.limits import bisection_budget
from ccbook.lmi.program import Lmi, LmiProgram, block, he

__all__ = ["T_MIN", "OPTIONS", "margin_test", "lemma8_lmis", "lemma9_lmis", "largest_feasible"]

#: The smallest margin t accepted as "feasible".
T_MIN = 1e-6

#: Solver options of the Lemma 8 and 9 programs (``LmiProgram(..., options=OPTIONS)``). Clarabel without
#: iterative refinement of its KKT solves: a 14×14 four-vertex solve takes ~34 ms instead of ~52 ms,
#: with the same h̄ and verdicts over the umr-et panel's slider settings (measured); the margin t and the
#: numpy re-check of every LMI judge the point either way.
OPTIONS = MappingProxyType({"CLARABEL": MappingProxyType({"iterative_refinement_enable": False})})


def margin_test(program: LmiProgram, values, solver: str = "CLARABEL"):
    """Solve a margin program (``LmiProgram(..., maximize_margin=True)``): ``(t, solution)``.

    ``solution`` is ``None`` unless t ≥ ``T_MIN`` and every LMI passes its numpy re-check; t is −inf
    when the solver stopped without a point. This is the ``test`` of :func:`largest_feasible`.
    """
    try:
        sol = program.solve(values, solver=solver, require=False)
    except InfeasibleDesign:
        return -np.inf, None
    t = float(sol.values["t"])
    if t < T_MIN or not all(m.passed for m in sol.margins.values()):
        return t, None
    return t, sol


def _zeros(r: int, c: int) -> np.ndarray:
    return np.zeros((r, c))


def lemma8_lmis(B, D, count: int, *, form: str) -> list[Lmi]:
    """The LMIs of Lemma 8 ((72) as printed, or the derivation above) for K and R given.

    Names used: variables P2, P3, S1, R1, S12; parameters A{j} (j < count), R, kR = 2κ1 R, BK, E, h2, gamma.
    """
    n, q = D.shape

    def valid(j):
        def build(v):
            A, P2, P3, R1, S12, E = v[f"A{j}"], v["P2"], v["P3"], v["R1"], v["S12"], v["E"]
            return block(
                [
                    [v["kR"] + v["S1"] - E * R1 + he(P2.T @ A), v["R"] - P2.T + A.T @ P3,
                     E * (R1 - S12) + P2.T @ v["BK"], E * S12, P2.T @ D],
                    [None, -he(P3) + v["h2"] * R1, P3.T @ v["BK"], _zeros(n, n), P3.T @ D],
                    [None, None, -E * (2 * R1 - he(S12)), E * (R1 - S12), _zeros(n, q)],
                    [None, None, None, -E * (v["S1"] + R1), _zeros(n, q)],
                    [None, None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    def printed(j):
        def build(v):
            A, P2, P3, R1, E = v[f"A{j}"], v["P2"], v["P3"], v["R1"], v["E"]
            return block(
                [
                    [he(P2 @ A) + v["S1"] + 2 * E * R1, v["R"] - P2.T + P3 @ A,
                     E * R1 + P2.T @ v["BK"], P2.T @ D],
                    [None, -2 * P3.T + v["h2"] * R1, P3.T @ v["BK"], P3.T @ D],
                    [None, None, -E * (R1 + v["S1"]), _zeros(n, q)],
                    [None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    tag = "" if count == 1 else "[{}]"
    if form == "thesis":
        lmis = [Lmi("(72)" + tag.format(j), printed(j), strict=True) for j in range(count)]
        lmis += [Lmi(f"{k} ≻ 0", lambda v, k=k: v[k], positive=True) for k in ("P2", "P3", "R1", "S1")]
        return lmis
    lmis = [Lmi("(72)" + tag.format(j), valid(j), strict=True) for j in range(count)]
    lmis += [
        Lmi("S1 ≻ 0", lambda v: v["S1"], positive=True),
        Lmi("[R1, S12; ⋆, R1] ⪰ 0", lambda v: block([[v["R1"], v["S12"]], [None, v["R1"]]]), positive=True),
    ]
    return lmis


def lemma9_lmis(B, D, count: int, *, form: str, input_bound: bool = True) -> list[Lmi]:
    """The LMIs of Lemma 9 and (80): the derivation above, or (79) as printed.

    Names used: variables X (P2 of the thesis), Pb (P1), S, R1, S12, Y; parameters A{j}, eA{j} = εA_j,
    E, h2, eps, k2 = 2κ2, gamma, c80, X2, u2 (and, for the thesis form, the printed c80).
    """
    n, p = B.shape
    q = D.shape[1]

    def valid(j):
        def build(v):
            A, X, Pb, R1, S12, E, Y = v[f"A{j}"], v["X"], v["Pb"], v["R1"], v["S12"], v["E"], v["Y"]
            return block(
                [
                    [he(A @ X) + v["k2"] * Pb + v["S"] - E * R1, Pb - X + X.T @ v[f"eA{j}"].T,
                     E * (R1 - S12) + B @ Y, E * S12, D],
                    [None, -v["eps"] * he(X) + v["h2"] * R1, v["eps"] * (B @ Y), _zeros(n, n), v["eps"] * D],
                    [None, None, -E * (2 * R1 - he(S12)), E * (R1 - S12), _zeros(n, q)],
                    [None, None, None, -E * (v["S"] + R1), _zeros(n, q)],
                    [None, None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    def printed(j):
        def build(v):
            A, X, R1, E, Y = v[f"A{j}"], v["X"], v["R1"], v["E"], v["Y"]
            return block(
                [
                    [he(A @ X) + v["k2"] * v["S"] - E * R1, v["Pb"] - X + v[f"eA{j}"] @ X, E * R1 + B @ Y, D],
                    [None, -2 * v["eps"] * X + v["h2"] * R1, v["eps"] * (B @ Y), v["eps"] * D],
                    [None, None, -E * (R1 + v["S"]), _zeros(n, q)],
                    [None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    tag = "" if count == 1 else "[{}]"
    schur80 = Lmi("(80)", lambda v: block([[v["c80"] * v["Pb"], v["X"].T], [None, v["X2"]]]), positive=True)
    if form == "thesis":
        lmis = [Lmi("(79)" + tag.format(j), printed(j), strict=True) for j in range(count)] + [schur80]
        lmis += [Lmi(f"{k} ≻ 0", lambda v, k=k: v[k], positive=True) for k in ("X", "Pb", "R1", "S")]
        return lmis
    lmis = [Lmi("(79)" + tag.format(j), valid(j), strict=True) for j in range(count)]
    lmis += [
        schur80,
        Lmi("P1 ≻ 0", lambda v: v["Pb"], positive=True),
        Lmi("S ≻ 0", lambda v: v["S"], positive=True),
        Lmi("[R1, S12; ⋆, R1] ⪰ 0", lambda v: block([[v["R1"], v["S12"]], [None, v["R1"]]]), positive=True),
    ]
    if input_bound:
        lmis += [
            Lmi(
                f"input bound[{i}]",
                lambda v, i=i: block([[he(v["X"]) - v["X2"], v["Y"][i : i + 1, :].T], [None, v["u2"][i]]]),
                positive=True,
            )
            for i in range(p)
        ]
    return lmis


def largest_feasible(
    test: Callable[[float], tuple], lo: float, hi: float, *, tol: float, split: str = "margin"
):
    """Algorithm 5.2 with its branches the right way round: the largest h in [lo, hi] that passes.

    Parameters
    ----------
    test : callable
        ``test(h) -> (t, found)``: the margin t and a solution, ``found`` is ``None`` when h fails.
    lo, hi : float
        h_min (must pass) and the search limit h_max.
    tol : float
        Stop when the bracket [passed, failed] is shorter than ``tol``. (The printed loop test
        ``h_b > 2εh_min`` never ends, since h_b ≥ h_min.)
    split : {"margin", "midpoint"}
        The midpoint (bisection) or where the line through the margins at the ends crosses zero
        (false position with Illinois halving, tol/2 inside the bracket, and, after the midpoint's
        count of cuts, a midpoint cut after any that does not halve it); "margin" needs fewer solves.

    Returns
    -------
    (h, found, tests)
        h is the last h that passed (never an untested midpoint); ``tests`` counts the solves.

    Raises
    ------
    InfeasibleDesign
        When the LMIs fail already at ``lo``.
    InvalidInput
        Before any solve, if ``tol`` needs more than ``MAX_BISECTION`` halvings (at most 3× as many tests).
    """
    if split not in ("margin", "midpoint"):
        raise InvalidInput("split", split, "must be 'margin' or 'midpoint'")
    halvings = bisection_budget(lo, hi, tol)
    t_lo, best = test(lo)
    tests = 1
    if best is None:
        raise InfeasibleDesign(
            "Lemma 9", f"the LMIs fail already at h = h_min = {lo:g} (margin t = {t_lo:.3g})"
        )
    t_hi, side = np.nan, 0
    if split == "margin":
        t_hi, found = test(hi)
        tests += 1
        if found is not None:
            return hi, found, tests
    halve_next = False
    for k in range(3 * halvings):
        if hi - lo <= tol:
            break
        h, width = 0.5 * (lo + hi), hi - lo
        if split == "margin" and not halve_next and np.isfinite(t_hi) and t_lo > t_hi:
            h = lo + (hi - lo) * t_lo / (t_lo - t_hi)
            h = min(max(h, lo + 0.5 * tol), hi - 0.5 * tol)
        t, found = test(h)
        tests += 1
        if found is None:
            hi, t_hi = h, t
            t_lo = 0.5 * t_lo if side < 0 else t_lo
            side = -1
        else:
            lo, t_lo, best = h, t, found
            t_hi = 0.5 * t_hi if side > 0 else t_hi
            side = 1
        halve_next = k >= halvings and not halve_next and hi - lo > 0.5 * width
    return lo, best, tests
