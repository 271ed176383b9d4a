"""The interval predictor (31), the sampled predictor (35) and the feedback (37), each written once.

Their numbers are NamedTuples (:class:`PredictorModel`, :class:`SampledModel`, :class:`FeedbackGains`),
built by :attr:`ccbook.methods.interval._predictor.IntervalPredictor.kernel`,
:attr:`ccbook.methods.interval._predictor.SampledPredictor.kernel` and :func:`feedback_gains`, and the three
maps are :func:`velocity`, :func:`sampled_step` and :func:`feedback_input` (:func:`ccbook.sim._kernels.kernel`
functions: compiled in the closed loops, plain Python where the engine steps the controller object). The
switched law (36) that uses them is :mod:`ccbook.methods.interval._law`. The numpy methods of the predictor
classes (``velocity``, ``step``, ``affine_piece``) are the matrix form the MPC and the certificate work with.

Notes
-----
With z = (x̲, x̄) ∈ R^{2n}, z⁺ = max(z, 0), z⁻ = max(−z, 0), g(z) = 𝒜1 z⁺ + 𝒜2 z⁻:

    ż = 𝒜0 z + ℬ u + δ + g(z),                                                    (31)
    ẑ₊ = Ā0 ẑ + B̄ u + d + 𝒢 g(ẑ),  d = δ_k + φ̄,  φ̄ = (−(Φ*|c|)_lower, (Φ*|c|)_upper),   (35)
    û = K0 ẑ + K1 ẑ⁺ + K2 ẑ⁻ + S1 d(ẑ, û),                                         (37)

c = ż of (31) at (ẑ, u), the velocity at the sample. (37) is an equation in û (d depends on û through
c); the map is a contraction with factor ‖S1‖‖Φ*ℬ‖ (about 1e-3 here) and :data:`ITERATIONS`
fixed-point steps from û = K0 ẑ + K1 ẑ⁺ + K2 ẑ⁻ + S1 δ_k solve it to rounding. Every sum runs over
its index in order (the numpy form sums in the order its BLAS chooses: the two agree to rounding).
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from ccbook.sim._controllers import row_dot
from ccbook.sim._kernels import kernel

__all__ = [
    "PredictorModel",
    "SampledModel",
    "FeedbackGains",
    "feedback_gains",
    "velocity",
    "sampled_step",
    "feedback_input",
    "ITERATIONS",
]

#: fixed-point steps that solve (37) for û (module notes)
ITERATIONS = 4


def _inline(function):
    """A helper of the kernels below, inlined into them by numba (a call per row would cost more)."""
    return numba.njit(inline="always")(function)


class PredictorModel(NamedTuple):
    """The matrices of (31): 𝒜0, 𝒜1, 𝒜2 (2n, 2n), ℬ (2n, p) and δ (2n,)."""

    A0: np.ndarray
    A1: np.ndarray
    A2: np.ndarray
    B: np.ndarray
    delta: np.ndarray


class SampledModel(NamedTuple):
    """The matrices of (35): (31)'s, Ā0 = e^{𝒜0 h}, B̄ = 𝒢ℬ, 𝒢 (2n, 2n), δ_k = 𝒢δ (2n,), the bound Φ*."""

    ip: PredictorModel
    Abar: np.ndarray
    Bbar: np.ndarray
    G: np.ndarray
    delta_k: np.ndarray
    Phi: np.ndarray


class FeedbackGains(NamedTuple):
    """The gains of (37): K0, K1, K2 and S1, each (p, 2n)."""

    K0: np.ndarray
    K1: np.ndarray
    K2: np.ndarray
    S1: np.ndarray


def feedback_gains(design) -> FeedbackGains:
    """The gains of a Lemma 6 or certified design (its matrices ``K0``, ``K1``, ``K2``, ``S1``)."""
    m = design.matrices
    return FeedbackGains(*(np.ascontiguousarray(m[k], dtype=float) for k in ("K0", "K1", "K2", "S1")))


@_inline
def _pos(A, i, z):
    """(A z⁺)_i."""
    acc = 0.0
    for j in range(z.shape[0]):
        acc += A[i, j] * (z[j] if z[j] > 0.0 else 0.0)
    return acc


@_inline
def _neg(A, i, z):
    """(A z⁻)_i."""
    acc = 0.0
    for j in range(z.shape[0]):
        acc += A[i, j] * (-z[j] if z[j] < 0.0 else 0.0)
    return acc


@_inline
def _d(Phi, delta_k, i, c):
    """d_i = (δ_k + φ̄)_i for the velocity c: δ_k,i ∓ (Φ*|c|)_i (− on the lower bounds)."""
    acc = 0.0
    for j in range(c.shape[0]):
        acc += Phi[i, j] * abs(c[j])
    return delta_k[i] + (-acc if 2 * i < c.shape[0] else acc)


@kernel
def velocity(ip, z, u, c):
    """ż of (31) at (z, u) into ``c``: 𝒜0 z + ℬ u + δ + g(z) (z, c (2n,), u (p,))."""
    A0, A1, A2, B, delta = ip.A0, ip.A1, ip.A2, ip.B, ip.delta
    for i in range(z.shape[0]):
        c[i] = row_dot(A0, i, z) + row_dot(B, i, u) + delta[i] + (_pos(A1, i, z) + _neg(A2, i, z))


@kernel
def sampled_step(sp, z, u, out):
    """ẑ₊ of (35) from ẑ = ``z`` under ``u`` into ``out`` (z, out (2n,), distinct; u (p,))."""
    ip, Abar, Bbar, G, delta_k, Phi = sp.ip, sp.Abar, sp.Bbar, sp.G, sp.delta_k, sp.Phi
    A1, A2 = ip.A1, ip.A2
    m = z.shape[0]
    c, g = np.empty(m), np.empty(m)
    velocity(ip, z, u, c)
    for i in range(m):
        g[i] = _pos(A1, i, z) + _neg(A2, i, z)
    for i in range(m):
        out[i] = row_dot(Abar, i, z) + row_dot(Bbar, i, u) + _d(Phi, delta_k, i, c) + row_dot(G, i, g)


@kernel
def feedback_input(gains, sp, z, u):
    """û of (37) at ẑ = ``z`` into ``u`` (p,), before any clip (module notes)."""
    K0, K1, K2, S1 = gains.K0, gains.K1, gains.K2, gains.S1
    ip, delta_k, Phi = sp.ip, sp.delta_k, sp.Phi
    m, p = z.shape[0], u.shape[0]
    base, c, d = np.empty(p), np.empty(m), np.empty(m)
    for i in range(p):
        base[i] = row_dot(K0, i, z) + _pos(K1, i, z) + _neg(K2, i, z)
        u[i] = base[i] + row_dot(S1, i, delta_k)
    for _ in range(ITERATIONS):
        velocity(ip, z, u, c)
        for j in range(m):
            d[j] = _d(Phi, delta_k, j, c)
        for i in range(p):
            u[i] = base[i] + row_dot(S1, i, d)
