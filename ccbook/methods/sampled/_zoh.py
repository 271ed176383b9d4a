"""The exact discretisation of a sampled-data loop: an independent check of a certified period.

For ẋ = A x + B K x(t_k) on [t_k, t_k + h), x(t_k + h) = Φ(h) x(t_k) with

    Φ(h) = e^{Ah} + ∫₀ʰ e^{As} ds B K,

both blocks read off one matrix exponential, exp([[A, B], [0, 0]] h) = [[e^{Ah}, Γ(h)], [0, I]]
(scipy.linalg.expm). If a Lyapunov–Krasovskii certificate holds for every sampling interval up to h̄
and every convex mix of the vertices, then the frozen vertex systems sampled periodically at any
h ≤ h̄ are stable: ρ(Φ_j(h)) < 1. That necessary condition is tested here with numpy and scipy
alone, without the LMIs; :func:`c2d_check` repeats Φ with python-control's zero-order hold.

:func:`sampled_check` tests the uniform grid h_k = kΔ, Δ = h̄/num, k = 1 … num, where one expm per vertex
suffices: exp(M kΔ) = exp(M Δ)^k exactly, and the k − 1 products add rounding of about k·10⁻¹⁶.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from ccbook._validation import as_matrix, as_positive
from ccbook.errors import InvalidInput

__all__ = ["transition", "spectral_radii", "c2d_check", "sampled_check"]


def transition(A, B, K, *, h: float) -> np.ndarray:
    """Φ(h) = e^{Ah} + Γ(h) B K, shape (n, n), from one expm of the augmented matrix."""
    A = as_matrix("A", A)
    n = A.shape[0]
    B = as_matrix("B", B, (n, None))
    K = as_matrix("K", K, (B.shape[1], n))
    p = B.shape[1]
    aug = np.zeros((n + p, n + p))
    aug[:n, :n], aug[:n, n:] = A, B
    E = expm(aug * as_positive("h", h))
    return E[:n, :n] + E[:n, n:] @ K


def _augmented(vertex_systems, B, K):
    """[[A_j, B], [0, 0]] for every vertex, shape (N, n + p, n + p), with n and the checked K."""
    mats = np.asarray(vertex_systems, dtype=float)
    if mats.ndim != 3 or mats.shape[1] != mats.shape[2]:
        raise InvalidInput("vertex_systems", vertex_systems, "must have shape (N, n, n)")
    N, n = mats.shape[:2]
    B = as_matrix("B", B, (n, None))
    K = as_matrix("K", K, (B.shape[1], n))
    aug = np.zeros((N, n + B.shape[1], n + B.shape[1]))
    aug[:, :n, :n], aug[:, :n, n:] = mats, B
    return aug, n, K


def _radii(E, n: int, K) -> np.ndarray:
    """The spectral radius of Φ = E₁₁ + E₁₂ K for every leading index of the augmented exponentials E."""
    Phi = E[..., :n, :n] + E[..., :n, n:] @ K
    return np.max(np.abs(np.linalg.eigvals(Phi)), axis=-1)


def spectral_radii(vertex_systems, B, K, *, periods) -> np.ndarray:
    """ρ(Φ_j(h)) for every vertex j and period h, shape (N, len(periods)) (one batched expm)."""
    aug, n, K = _augmented(vertex_systems, B, K)
    hs = np.atleast_1d(np.asarray(periods, dtype=float))
    if np.any(hs <= 0) or not np.all(np.isfinite(hs)):
        raise InvalidInput("periods", periods, "must be positive and finite")
    return _radii(expm(aug[:, None] * hs[None, :, None, None]), n, K)


def _grid_radii(vertex_systems, B, K, *, step: float, num: int) -> np.ndarray:
    """ρ(Φ_j(kΔ)), k = 1 … num, shape (N, num), from powers of exp([[A_j, B], [0, 0]] Δ) (module notes)."""
    aug, n, K = _augmented(vertex_systems, B, K)
    E = np.empty((aug.shape[0], num) + aug.shape[1:])
    E[:, 0] = expm(aug * step)
    for k in range(1, num):
        E[:, k] = E[:, k - 1] @ E[:, 0]
    return _radii(E, n, K)


def c2d_check(A, B, K, *, h: float) -> float:
    """Max |Φ − Φ_c2d|: our Φ(h) against python-control's zero-order-hold discretisation.

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, p)
    K : array_like, shape (p, n)
        The plant ẋ = Ax + Bu and the gain held over a period (u = K x(t_k)).
    h : float
        The period [s].

    Returns
    -------
    float
        The largest entrywise difference (rounding: about 1e-15).
    """
    from control import c2d, ss

    n = np.shape(A)[0]
    sysd = c2d(ss(A, B, np.eye(n), np.zeros((n, np.shape(B)[1]))), h, method="zoh")
    return float(np.max(np.abs(transition(A, B, K, h=h) - (sysd.A + sysd.B @ np.asarray(K, float)))))


def sampled_check(vertex_systems, B, K, *, h_bar: float, num: int = 40) -> dict:
    """The independent validity check of a period: ρ(Φ_j(h)) < 1 for every vertex and h ∈ (0, h̄].

    Parameters
    ----------
    vertex_systems : array_like, shape (N, n, n)
        A0 + A_j at every vertex.
    B : array_like, shape (n, p)
    K : array_like, shape (p, n)
        The gain held over a period.
    h_bar : float
        The largest period h̄ [s] to check.
    num : int
        The number of periods on the grid (h̄/num, ..., h̄).

    Returns
    -------
    dict
        ``passed``, ``worst`` (the largest ρ over the grid), ``vertex`` and ``h`` where it occurs,
        ``radii`` (N, num) and ``periods`` (num,).
    """
    hs = np.linspace(as_positive("h_bar", h_bar) / num, h_bar, num)
    radii = _grid_radii(vertex_systems, B, K, step=h_bar / num, num=num)
    j, k = np.unravel_index(np.argmax(radii), radii.shape)
    worst = float(radii[j, k])
    return {
        "passed": worst < 1.0,
        "worst": worst,
        "vertex": int(j),
        "h": float(hs[k]),
        "radii": radii,
        "periods": hs,
    }
