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

from ccbook._validation import as_matrix, as_square
from ccbook.errors import InvalidInput

__all__ = ["zfree_margin", "rounding_search"]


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


def rounding_search(
    vertices, R, P, K, B, gamma: float, *, half, order: str = "AX", starts: int = 8, seed: int = 0
):
    """The smallest :func:`zfree_margin` found over the rounding box of a printed point, and where.

    The printed digits fix R, P only to ±half[0], ±half[1] per entry (symmetric perturbations) and K to
    ±half[2]. A bounded search (Powell's method from ``starts`` seeded points in the box) looks for a point
    of the box where the necessary condition holds (value < 0). It is a search, not a proof: a positive
    value says that none was found.

    Parameters
    ----------
    vertices, R, P, K, B, gamma, order
        As in :func:`zfree_margin`.
    half : (float, float, float)
        Half the last printed digit of R, P and K.
    starts : int
        Number of starting points, at least 1 (the search is bounded by it and by Powell's iteration limit).
    seed : int
        Seed of the starting points.

    Returns
    -------
    (float, (ndarray, ndarray, ndarray))
        The smallest value found and the rounded point (R, P, K) where it was found.
    """
    from scipy.optimize import minimize

    R, P, K = (np.asarray(M, float) for M in (R, P, K))
    n, p = R.shape[0], K.shape[0]
    iu = np.triu_indices(n)
    m = iu[0].size

    def point(x):
        def sym(v):
            S = np.zeros((n, n))
            S[iu] = v
            return S + np.triu(S, 1).T

        return R + sym(x[:m]), P + sym(x[m : 2 * m]), K + x[2 * m :].reshape(p, n)

    scale = np.repeat(np.asarray(half, float), [m, m, p * n])
    rng = np.random.default_rng(seed)
    best = (zfree_margin(vertices, R, P, K, B, gamma, order=order), np.zeros(scale.size))
    for _ in range(max(1, int(starts))):
        res = minimize(
            lambda x: zfree_margin(vertices, *point(x), B, gamma, order=order),
            rng.uniform(-1.0, 1.0, scale.size) * scale,
            bounds=list(zip(-scale, scale, strict=True)),
            method="Powell",
            options={"maxiter": 200},
        )
        if res.fun < best[0]:
            best = (float(res.fun), res.x)
    return best[0], point(best[1])
