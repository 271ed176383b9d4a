"""The motion of the predicted interval between samples, bounded over the whole of (t_k, t_k + h].

For τ ∈ [0, h], the predictor (31) restarted from ẑ_k under the held u_k is
z(τ) = ẑ_k + v(τ) with v̇ = 𝒜0 v + c_k + (g(z) − g(ẑ_k)), v(0) = 0, so

    v(τ) = Γ(τ) c_k + ∫₀^τ e^{𝒜0(τ−r)} (g(z(r)) − g(ẑ_k)) dr,     Γ(τ) = ∫₀^τ e^{𝒜0 r} dr,

and the integral is bounded entrywise by Φ(τ)|c_k|, the discretisation bound of
:mod:`ccbook.methods.interval.predictor` at τ. 𝒜0 and 𝒜0 + ℒ are Metzler, so Γ(τ) and Φ(τ) are
non-negative and non-decreasing in τ; the engine's Euler recursion of (31) has the same structure with
sums of non-negative powers. For a face r_i = r_i⁺ − r_i⁻ and every τ ∈ [0, h]

    r_i z(τ) ≤ r_i ẑ_k + (r_i⁺Γ*) c_k⁺ + (r_i⁻Γ*) c_k⁻ + (|r_i| Φ*) |c_k|,

with Γ* = max(Γ(h), Γ_E) and Φ* ≥ max(Φ(h), Φ_E) (the predictor's Φ*),

which bounds the whole interval (0, h], not a grid of times. :func:`excursion_peak` maximises the
right side over ℛ piece by piece: it is a maximum of linear functions of ẑ there.
"""

from __future__ import annotations

import numpy as np

from ccbook.methods.interval.pieces import Pieces, support
from ccbook.methods.interval.predictor import SampledPredictor, sign_patterns

__all__ = ["excursion_matrix", "excursion_peak", "excursion_at"]


def excursion_matrix(sampled: SampledPredictor) -> np.ndarray:
    """Γ* = max(Γ(h), Γ_E) ≥ 0, shape (2n, 2n): the drift term of the inter-sample bound (module notes).

    Γ(h) = ∫₀ʰ e^{𝒜0 r} dr is the predictor's 𝒢; Γ_E = Σ_{j<h/dt} (I + dt𝒜0)^j dt its Euler counterpart.
    """
    m = 2 * sampled.n
    Gamma = sampled.G.copy()
    if sampled.dt is not None:
        steps = int(round(sampled.h / sampled.dt))
        E = np.block(
            [
                [np.eye(m) + sampled.dt * sampled.ip.calA0, sampled.dt * np.eye(m)],
                [np.zeros((m, m)), np.eye(m)],
            ]
        )
        Gamma = np.maximum(Gamma, np.linalg.matrix_power(E, steps)[:m, m:])
    return Gamma


def excursion_peak(sampled: SampledPredictor, pieces: Pieces, x, *, faces) -> np.ndarray:
    """Upper bound of r_i z(τ) over ẑ_k ∈ ℛ and τ ∈ [0, h], per face r_i (shape (k,)).

    Per velocity entry the bound is a_j c_j⁺ + b_j c_j⁻ + φ_j|c_j| = max((a_j + φ_j)c_j, −(b_j + φ_j)c_j)
    (a = Γ*ᵀr⁺, b = Γ*ᵀr⁻, φ = Φ*ᵀ|r|, all ≥ 0), so the bound is the maximum over the 2^{2n} sign
    patterns ε of linear forms r_i ẑ + w_εᵀc; on a piece c = Cẑ + c0, and a linear function's maximum
    over ℛ is its support sqrt(vᵀXv) plus its constant.
    """
    faces = np.atleast_2d(np.asarray(faces, dtype=float))
    signs = 2.0 * sign_patterns(faces.shape[1]) - 1.0
    Gamma, Phi = excursion_matrix(sampled), sampled.Phi
    peak = np.full(faces.shape[0], -np.inf)
    for i, r in enumerate(faces):
        a, b = Gamma.T @ np.maximum(r, 0.0), Gamma.T @ np.maximum(-r, 0.0)
        phi = Phi.T @ np.abs(r)
        w = np.where(signs > 0, a + phi, -(b + phi))
        v = r[None, None, :] + np.einsum("pji,ej->pei", pieces.C, w)
        val = support(v, x) + np.einsum("ej,pj->pe", w, pieces.c0)
        peak[i] = float(np.max(val))
    return peak


def excursion_at(sampled: SampledPredictor, z, u, *, faces) -> np.ndarray:
    """Upper bound of r_i z(τ) over τ ∈ [0, h] from one sample (ẑ_k, u_k) = (z, u), shape (k,)."""
    z = np.asarray(z, dtype=float)
    c = sampled.ip.velocity(z, u)
    faces = np.asarray(faces, dtype=float)
    Gamma = excursion_matrix(sampled)
    drift = np.maximum(faces, 0.0) @ Gamma @ np.maximum(c, 0.0) + np.maximum(
        -faces, 0.0
    ) @ Gamma @ np.maximum(-c, 0.0)
    return faces @ z + drift + np.abs(faces) @ sampled.Phi @ np.abs(c)
