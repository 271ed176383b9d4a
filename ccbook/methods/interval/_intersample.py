"""The motion of the predicted interval between samples, bounded over the whole of (t_k, t_k + h].

For τ ∈ [0, h], the predictor (31) restarted from ẑ_k under the held u_k is
z(τ) = ẑ_k + v(τ) with v̇ = 𝒜0 v + c_k + (g(z) − g(ẑ_k)), v(0) = 0, so

    v(τ) = Γ(τ) c_k + ∫₀^τ e^{𝒜0(τ−r)} (g(z(r)) − g(ẑ_k)) dr,     Γ(τ) = ∫₀^τ e^{𝒜0 r} dr,

and the integral is bounded entrywise by Φ(τ)|c_k|, the discretisation bound of
:mod:`ccbook.methods.interval._predictor` at τ. 𝒜0 and 𝒜0 + ℒ are Metzler, so Γ(τ) and Φ(τ) are
non-negative and non-decreasing in τ; the engine's Euler recursion of (31) has the same structure with
sums of non-negative powers. For a face r_i = r_i⁺ − r_i⁻ and every τ ∈ [0, h]

    r_i z(τ) ≤ r_i ẑ_k + (r_i⁺Γ*) c_k⁺ + (r_i⁻Γ*) c_k⁻ + (|r_i| Φ*) |c_k|,

with Γ* = max(Γ(h), Γ_E) and Φ* ≥ max(Φ(h), Φ_E) (the predictor's Φ*),

which bounds the whole interval (0, h], not a grid of times. :func:`excursion_peak` maximises the
right side over ℛ piece by piece: it is a maximum of linear functions of ẑ there.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from ccbook.errors import InvalidInput
from ccbook.methods.interval._pieces import Pieces, support
from ccbook.methods.interval._predictor import SampledPredictor, sign_patterns

__all__ = ["excursion_matrix", "excursion_peak", "InterSample"]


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


class InterSample:
    """A sharper bound of one sample's inter-sample motion: fine sub-steps, Γ(τ)c tabulated.

    For one sample (ẑ_k, u_k) the period is split into J sub-steps of δ = h/J. The sampled predictor
    (35) of period δ under the same held u_k is an outer bound of (31) at every sub-step (the inclusion
    argument of (35), applied J times), so x(t_k + jδ) lies in its j-th interval ẑ^{(j)}. Within a
    sub-step, from ẑ^{(j)}, the drift r_iΓ(τ)c is evaluated, not bounded by c⁺: on a grid of the exact
    flow (between grid points it moves by at most (Δ/2)|r_i| E |c|, E = e^{(𝒜0 + dI)δ} ≥ e^{𝒜0 τ}
    entrywise, d = max(−diag 𝒜0)) and at every step of the engine's Euler recursion. For τ ∈ [0, δ]

        r_i z(τ) ≤ r_i ẑ^{(j)} + max_τ r_iΓ(τ)c^{(j)} + |r_i|Φ*_δ|c^{(j)}|,

    and the largest over j bounds the whole period.

    Parameters
    ----------
    sampled : SampledPredictor
    faces : ndarray, shape (k, 2n)
    splits : int
        J (reduced to the largest divisor of h/dt not above it when the engine's step is set).
    grid : int
        Intervals of the exact-flow grid within one sub-step.
    """

    def __init__(self, sampled: SampledPredictor, faces, splits: int = 10, grid: int = 40):
        for name, val in (("splits", splits), ("grid", grid)):
            if int(val) != val or val < 1:
                raise InvalidInput(name, val, "must be an integer ≥ 1")
        J = int(splits)
        if sampled.dt is not None:
            count = int(round(sampled.h / sampled.dt))
            J = max(j for j in range(1, J + 1) if count % j == 0)
        self.splits, self.faces = J, np.atleast_2d(np.asarray(faces, dtype=float))
        self.sub = sampled.ip.sample(sampled.h / J, sampled.u_max, sampled.dt)
        A0, m, step = sampled.ip.calA0, 2 * sampled.n, self.sub.h / int(grid)
        piece = expm(np.block([[A0, np.eye(m)], [np.zeros((m, m)), np.zeros((m, m))]]) * step)
        flow, gamma1 = piece[:m, :m], piece[:m, m:]
        tables, G, E = [np.zeros((m, m))], np.zeros((m, m)), np.eye(m)
        for _ in range(int(grid)):  # Γ(τ + Δ) = Γ(τ) + e^{𝒜0 τ} Γ(Δ)
            G, E = G + E @ gamma1, E @ flow
            tables.append(G)
        if self.sub.dt is not None:
            dt, M, P, G = self.sub.dt, np.eye(m) + self.sub.dt * A0, np.eye(m), np.zeros((m, m))
            for _ in range(int(round(self.sub.h / dt))):  # Γ_E(j) = Σ_{i<j} (I + dt𝒜0)^i dt
                G, P = G + dt * P, P @ M
                tables.append(G)
        self.rows = np.einsum("ij,tjk->tik", self.faces, np.array(tables))  # r_i Γ(τ), shape (T, k, m)
        d = max(0.0, float(np.max(-np.diag(A0))))
        self.slope = np.abs(self.faces) @ expm((A0 + d * np.eye(m)) * self.sub.h) * (step / 2.0)
        self.drift = np.abs(self.faces) @ self.sub.Phi

    def peak(self, z, u) -> np.ndarray:
        """Upper bound of r_i z(τ) over τ ∈ [0, h] from the sample (z, u), shape (k,)."""
        zj = np.asarray(z, dtype=float)
        top = np.full(self.faces.shape[0], -np.inf)
        for _ in range(self.splits):
            c = self.sub.ip.velocity(zj, u)
            here = self.faces @ zj + np.max(self.rows @ c, axis=0) + (self.slope + self.drift) @ np.abs(c)
            top = np.maximum(top, here)
            zj = self.sub.step(zj, u)
        return top
