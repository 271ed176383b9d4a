"""The closed loop (35)+(37) piece by piece, and the exact worst cases that certify a safe set ℛ.

On the region where ẑ has the sign pattern s (orthant) and the velocity c = ż of (31) at the sample
has the sign pattern σ, the sampled predictor (35) is affine (:meth:`SampledPredictor.affine_piece`)

    ẑ₊ = F_sσ ẑ + H_σ u + e_σ,    c = C_s ẑ + ℬ u + δ,

and so is the law (37) û = K_s ẑ + S1 d_k (K_s = K0 + K1 S − K2 (I − S), d_k = δ_k + Φ_σ c):
solving u = K_s ẑ + S1(δ_k + Φ_σ(C_s ẑ + ℬ u + δ)) for u gives u = K_sσ ẑ + k_sσ, hence

    ẑ₊ = A_sσ ẑ + e_sσ,    A_sσ = F_sσ + H_σ K_sσ,    e_sσ = e_σ + H_σ k_sσ.

Every ẑ lies in some orthant and every c has some sign, so the 2^{2n} × 2^{2n} pieces cover the whole
closed loop exactly (on the boundaries between regions two pieces agree).

Notes
-----
**The worst case of V(ẑ₊) over ℛ** = {ẑᵀX⁻¹ẑ ≤ 1}, X = diag(x), one piece at a time, in closed form.
With ẑ = X^{½}y (‖y‖ ≤ 1) and M = X^{−½}AX^{½}, b = X^{−½}e, the level is ‖My + b‖² =
yᵀQy + 2gᵀy + bᵀb (Q = MᵀM = VΛVᵀ, g = Mᵀb, ĝ = Vᵀg). For every ν > λ_max(Q),

    ‖My + b‖² ≤ bᵀb + ν + Σ_i ĝ_i² / (ν − λ_i)        whenever ‖y‖ ≤ 1,

because the difference is ν(1 − ‖y‖²) + ‖(νI − Q)^{½}y − (νI − Q)^{−½}g‖² ≥ 0. The right side is
convex in ν and is minimised where Σ ĝ_i²/(ν − λ_i)² = 1 (the trust-region secular equation, a root in
(λ_max, λ_max + ‖g‖]); there the bound is attained by y = (νI − Q)⁻¹g, ‖y‖ = 1, so it *is* the maximum.
:func:`worst_level` returns the bound at the bisected root (an upper bound whatever the rounding) and the
value at that y (a lower bound): the certificate is the upper one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.methods.interval._predictor import SampledPredictor, sign_patterns

__all__ = ["Pieces", "closed_loop_pieces", "worst_level", "input_peak", "support"]

BISECTION_STEPS = 200


@dataclass(frozen=True)
class Pieces:
    """The closed-loop pieces, stacked; P = 4^{2n} pieces (orthant s major, velocity sign σ minor).

    Attributes
    ----------
    A : ndarray, shape (P, 2n, 2n)
    e : ndarray, shape (P, 2n)
        ẑ₊ = A ẑ + e on the piece.
    K : ndarray, shape (P, p, 2n)
    k : ndarray, shape (P, p)
        u = K ẑ + k on the piece.
    C : ndarray, shape (P, 2n, 2n)
    c0 : ndarray, shape (P, 2n)
        Velocity c = C ẑ + c0 at the sample, on the piece.
    s, sigma : ndarray, shape (P, 2n)
        The orthant (1 for ẑ_i ≥ 0) and the velocity sign (1 for c_i ≥ 0) of each piece.
    """

    A: np.ndarray
    e: np.ndarray
    K: np.ndarray
    k: np.ndarray
    C: np.ndarray
    c0: np.ndarray
    s: np.ndarray
    sigma: np.ndarray


def closed_loop_pieces(sampled: SampledPredictor, gains) -> Pieces:
    """Every affine piece of (35) under (37) (module notes); ``gains`` maps K0, K1, K2 (and S1, else 0).

    The pieces are computed as stacks, orthant s major and velocity sign σ minor: each one is what
    :meth:`SampledPredictor.affine_piece` and the solve of the module notes give for its (s, σ), the
    same operations in the same order (the tests compare them).
    """
    ip = sampled.ip
    m, p = 2 * ip.n, ip.p
    K0, K1, K2 = (np.asarray(gains[k], dtype=float).reshape(p, m) for k in ("K0", "K1", "K2"))
    S1 = np.asarray(gains["S1"], dtype=float).reshape(p, m) if "S1" in gains else np.zeros((p, m))
    patterns = sign_patterns(m)
    count = len(patterns)
    s = np.repeat(patterns, count, axis=0)  # (P, m): orthant of each piece
    sigma = np.tile(patterns, (count, 1))  # (P, m): velocity sign of each piece
    Gs = ip.calA1 * patterns[:, None, :] - ip.calA2 * (1.0 - patterns[:, None, :])  # per orthant
    C_s = ip.calA0 + Gs
    AG_s = sampled.Abar + sampled.G @ Gs
    K_s = K0 + K1 * patterns[:, None, :] - K2 * (1.0 - patterns[:, None, :])
    PhiS = _phi_sigma(sampled, patterns)  # per velocity sign
    H_sig = sampled.Bbar + PhiS @ ip.calB
    e_sig = sampled.delta_k + PhiS @ ip.delta
    PhiS_p, C = np.tile(PhiS, (count, 1, 1)), np.repeat(C_s, count, axis=0)
    F = np.repeat(AG_s, count, axis=0) + PhiS_p @ C
    H, e = np.tile(H_sig, (count, 1, 1)), np.tile(e_sig, (count, 1))
    lhs = np.eye(p) - S1 @ PhiS_p @ ip.calB
    Kp = np.linalg.solve(lhs, np.repeat(K_s, count, axis=0) + S1 @ PhiS_p @ C)
    rhs = S1 @ (sampled.delta_k + PhiS_p @ ip.delta)[:, :, None]
    kp = np.linalg.solve(lhs, rhs)[:, :, 0]
    return Pieces(
        A=F + H @ Kp,
        e=e + (H @ kp[:, :, None])[:, :, 0],
        K=Kp,
        k=kp,
        C=C + ip.calB @ Kp,
        c0=ip.delta + (ip.calB @ kp[:, :, None])[:, :, 0],
        s=s,
        sigma=sigma,
    )


def _phi_sigma(sampled: SampledPredictor, sigma) -> np.ndarray:
    """Φ_σ = diag(−1, …, −1, 1, …, 1) Φ* diag(2σ − 1): φ̄_k = Φ_σ c on velocity sign σ (shape (..., m))."""
    n = sampled.n
    sign = np.concatenate([-np.ones(n), np.ones(n)])
    flip = np.where(np.asarray(sigma) > 0.5, 1.0, -1.0)
    return (sign[:, None] * sampled.Phi) * flip[..., None, :]


def worst_level(A, e, x) -> tuple[np.ndarray, np.ndarray]:
    """Max over ℛ = {ẑᵀdiag(x)⁻¹ẑ ≤ 1} of V(Aẑ + e) = (Aẑ + e)ᵀdiag(x)⁻¹(Aẑ + e), per piece.

    Parameters
    ----------
    A : array_like, shape (P, m, m)
    e : array_like, shape (P, m)
    x : array_like, shape (m,)
        The positive diagonal of X.

    Returns
    -------
    upper, lower : ndarray, shape (P,)
        A certified upper bound (weak duality at the bisected ν) and the value attained at a point of
        ∂ℛ; they agree to rounding (module notes).
    """
    A, e = np.asarray(A, dtype=float), np.asarray(e, dtype=float)
    x = np.asarray(x, dtype=float)
    if np.any(~(x > 0)):
        raise InvalidInput("x", x, "must be a positive diagonal")
    r = np.sqrt(x)
    M = A * r[None, None, :] / r[None, :, None]
    b = e / r[None, :]
    Q = np.einsum("pji,pjk->pik", M, M)
    g = np.einsum("pji,pj->pi", M, b)
    lam, V = np.linalg.eigh(Q)
    gh2 = np.einsum("pji,pj->pi", V, g) ** 2
    top = lam[:, -1]
    lo = top.copy()
    hi = top + np.sqrt(gh2.sum(axis=1)) + 1e-300
    for _ in range(BISECTION_STEPS):  # the secular equation; each step halves the bracket
        mid = 0.5 * (lo + hi)
        with np.errstate(divide="ignore"):
            slope = np.sum(gh2 / (mid[:, None] - lam) ** 2, axis=1)
        big = slope > 1.0
        lo = np.where(big, mid, lo)
        hi = np.where(big, hi, mid)
    nu = np.where(hi > top, hi, np.nextafter(top, np.inf))
    with np.errstate(divide="ignore", invalid="ignore"):
        gap = nu[:, None] - lam
        upper = np.sum(b * b, axis=1) + nu + np.sum(np.where(gh2 > 0, gh2 / gap, 0.0), axis=1)
        y = np.einsum("pij,pj->pi", V, np.einsum("pji,pj->pi", V, g) / gap)
    norm = np.linalg.norm(y, axis=1)
    y = np.where(norm[:, None] > 0, y / np.where(norm > 0, norm, 1.0)[:, None], V[:, :, -1])
    lower = np.sum((np.einsum("pij,pj->pi", M, y) + b) ** 2, axis=1)
    return upper, lower


def support(rows, x) -> np.ndarray:
    """Max over ℛ of rows·ẑ, i.e. sqrt(rᵀXr), for rows of shape (..., m)."""
    return np.sqrt(np.einsum("...j,j,...j->...", rows, x, rows))


def input_peak(pieces: Pieces, x) -> np.ndarray:
    """Max over ℛ and over the pieces of |u_j| (shape (p,)): sqrt(K_j X K_jᵀ) + |k_j|."""
    return np.max(support(pieces.K, x) + np.abs(pieces.k), axis=0)
