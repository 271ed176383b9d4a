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
v2 = x_τ − x_h. Add the descriptor identity 0 = 2[xᵀP2ᵀ + ẋᵀP3ᵀ][A x + BK x_τ + D w − ẋ] (P2, P3: free
multipliers, the thesis's P̃2, P̃3 of Lemma 8; notebook 05 writes them N2, N3, since the P2 printed in
Lemma 9 is X below). With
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
:data:`OPTIONS` to Clarabel. Each lemma owns its LMIs and its search: Φ and Lemma 8 in
:mod:`ccbook.methods.sampled._lemma8`, Ψ, (80) and Lemma 9 in :mod:`ccbook.methods.sampled._lemma9`, the
search for the largest h (Algorithm 5.2) in :mod:`ccbook.methods.sampled._algorithm52`.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from ccbook.errors import InfeasibleDesign
from ccbook.lmi._program import LmiProgram

__all__ = ["T_MIN", "OPTIONS", "margin_test"]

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
    when the solver stopped without a point. This is the ``test`` of the searches of
    :mod:`ccbook.methods.sampled._algorithm52`.
    """
    try:
        sol = program.solve(values, solver=solver, require=False)
    except InfeasibleDesign:
        return -np.inf, None
    t = float(sol.values["t"])
    if t < T_MIN or not all(m.passed for m in sol.margins.values()):
        return t, None
    return t, sol
