"""A necessary condition of the attractive-ellipsoid decrease LMIs, evaluated at a given point.

The decrease LMIs of chapters 3, 5 and 7 ((23a), (70a) with (70c), (114a)) share one structure: a
block [ψ, ⋆, γX1; ⋆, ⋆, 0; γX1, 0, −γX2] ≺ 0 (or ψ + M with M ≻ γX1X2⁻¹X1 by (70c)) whose (1,1)
block is ψ = He{A X1 + B Y}. Its principal submatrix without the Z-row gives, by a Schur
complement, the **Z-free necessary condition**

    ψ + γ X1 P X1 ≺ 0,    X1 = R⁻¹, P = X2⁻¹, Y = K X1,

which no choice of Z, δ or M can repair. It checks a printed point (R, P, K) with numpy alone.
"""

from __future__ import annotations

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.validation import as_matrix, as_square

__all__ = ["zfree_margin"]


def zfree_margin(vertices, R, P, K, B, gamma: float, *, order: str = "AX") -> float:
    """The largest λ_max(He{A X1 + B K X1} + γ X1 P X1) over the vertices: negative is necessary.

    Parameters
    ----------
    vertices : sequence of array_like, each shape (n, n)
        The matrices A in ψ (one per LMI; the printed shift forms have one).
    R, P : array_like, shape (n, n)
        The safe set ℰ(R) and the attractive set ℰ(P) of the point (X1 = R⁻¹, X2 = P⁻¹).
    K : array_like, shape (p, n)
        The gain, K = Y R.
    B : array_like, shape (n, p)
    gamma : float
        γ of the LMI.
    order : {"AX", "XA"}
        ψ's drift term He{A X1} (the congruence form) or He{X1 A} (as (70a) prints it).

    Returns
    -------
    float
        The largest eigenvalue; the LMI has no solution at this point if it is ≥ 0.

    Notes
    -----
    (114a) with the columns (ψ, Bδ − Yᵀ + Zᵀ, γX1): its principal submatrix of the first and last block
    rows is [ψ, γX1; γX1, −γX2] ≺ 0, i.e. ψ + γX1X2⁻¹X1 ≺ 0. For (70a), (70c): χ11 = ψ + M ≼ 0 and
    M ≻ γX1X2⁻¹X1 give the same condition.
    """
    R = as_square("R", R)
    n = R.shape[0]
    P, B = as_matrix("P", P, (n, n)), as_matrix("B", B, (n, None))
    K = as_matrix("K", K, (B.shape[1], n))
    if order not in ("AX", "XA"):
        raise InvalidInput("order", order, "must be 'AX' or 'XA'")
    X1 = np.linalg.inv(R)
    X1 = 0.5 * (X1 + X1.T)
    decay = float(gamma) * X1 @ P @ X1
    worst = -np.inf
    for A in vertices:
        A = as_matrix("A", A, (n, n))
        drift = A @ X1 if order == "AX" else X1 @ A
        psi = drift + drift.T + B @ K @ X1 + (B @ K @ X1).T + decay
        worst = max(worst, float(np.linalg.eigvalsh(0.5 * (psi + psi.T))[-1]))
    return worst
