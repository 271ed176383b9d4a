"""Interval predictors of chapter 4: the continuous predictor (31) and the sampled predictor (35).

For ẋ = (A0 + Σ_j α_j(x) A_j) x + B u + D w (Assumption 3) with w̲ ≤ w ≤ w̄ (Assumption 4), the
predictor state is z = (x̲, x̄) ∈ R^{2n} and

    ż = 𝒜0 z + 𝒜1 z⁺ + 𝒜2 z⁻ + ℬ u + δ,                                         (31)
    𝒜0 = diag(A0, A0),  𝒜1 = [[0, −ΔA⁻], [0, ΔA⁺]],  𝒜2 = [[−ΔA⁺, 0], [ΔA⁻, 0]],
    ℬ = (B; B),  δ = 𝒟 (w̲; w̄),  𝒟 = [[D⁺, −D⁻], [−D⁻, D⁺]],  ΔA^± = Σ_j A_j^±.

With A0 Metzler, x̲(0) ≤ x(0) ≤ x̄(0) gives x̲(t) ≤ x(t) ≤ x̄(t) for as long as x stays in the box on
which the polytopic description holds. Sampling with a held u gives the exact identity (33)–(34)

    z_{k+1} = Ā0 z_k + B̄ u_k + δ_k + 𝒢 g(z_k) + φ_k,   Ā0 = e^{𝒜0 h},  𝒢 = ∫₀ʰ e^{𝒜0 s} ds,

g(z) = 𝒜1 z⁺ + 𝒜2 z⁻, B̄ = 𝒢ℬ, δ_k = 𝒢δ, and the implementable predictor (35) replaces the unknown
φ_k by a bound: ẑ_{k+1} = Ā0 ẑ_k + B̄ u_k + d_k + 𝒢 g(ẑ_k), d_k = δ_k + φ̄_k.

The classes below build the matrices and give (31) and (35) in matrix form, vectorised, for the MPC
and the certificates; the closed loops step the kernels of :mod:`ccbook.methods.interval._kernels`
over the same matrices (each class's ``kernel``).

Notes
-----
**The discretisation bound (workbook form).** Write v(τ) = z(t_k + τ) − z_k, c_k = ż(t_k) =
𝒜0 z_k + ℬ u_k + δ + g(z_k) (the predictor's velocity at the sample). Entrywise
|g(z) − g(z')| ≤ ℒ |z − z'| with ℒ = |𝒜1| + |𝒜2| (z⁺ and z⁻ are 1-Lipschitz and 𝒜1, 𝒜2 act on
different columns), and 𝒜0 + ℒ is Metzler, so by the comparison lemma |v(τ)| ≤ m(τ) with
ṁ = (𝒜0 + ℒ) m + |c_k|, m(0) = 0. Then

    |φ_k| ≤ ∫₀ʰ e^{𝒜0 (h−τ)} ℒ m(τ) dτ = Φ(h) |c_k|,

Φ(h) being a block of one matrix exponential. The same argument on the Euler recursion of (31) with
step dt (what the simulation engine integrates) gives Φ_E, plus the exact term |G_E − 𝒢| |c_k| by
which the Euler sums differ from Ā0 and 𝒢; the workbook uses Φ* = max(Φ, Φ_E + |G_E − 𝒢|). So

    φ̄_k = (−(Φ*|c_k|)_lower, (Φ*|c_k|)_upper),   c_k = 𝒜0 ẑ_k + ℬ u_k + δ + g(ẑ_k),

keeps ẑ_{k+1} outside the continuous predictor restarted from ẑ_k, for the exact flow and for the
engine's Euler flow alike, whatever u_k is. It is evaluated at every sample from (ẑ_k, u_k)
("local"); with |u| ≤ u_max its supremum over the constraint box is a constant of the thesis's kind
(:meth:`SampledPredictor.uniform_bound`). The thesis's own chain (52)–(60) is in
:mod:`ccbook.methods.interval._safe_set`. No monotonicity of the sampled map is needed: each step
compares ẑ_{k+1} with (31) restarted from ẑ_k, which contains x on [t_k, t_{k+1}].
"""

from __future__ import annotations

from itertools import product

import numpy as np
from scipy.linalg import expm

from ccbook._validation import as_bound, as_matrix, as_positive, as_square, as_vector
from ccbook.core._intervals import neg, pos, require_metzler
from ccbook.errors import InvalidInput
from ccbook.methods.interval._kernels import PredictorModel, SampledModel

__all__ = ["IntervalPredictor", "SampledPredictor", "sign_patterns"]


def sign_patterns(m: int) -> np.ndarray:
    """Every 0/1 vector of length m, shape (2^m, m): the orthants of the predictor state."""
    return np.array(list(product((0.0, 1.0), repeat=m)))


class IntervalPredictor:
    """The continuous interval predictor (31) of an LPV system with bounded disturbance.

    Parameters
    ----------
    A0 : array_like, shape (n, n)
        Metzler (checked).
    vertices : array_like, shape (N, n, n)
        The A_j of Assumption 3 (for example ``PolytopicModel.vertices``).
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
    w_lo, w_hi : array_like, shape (q,)
        Constant disturbance bounds w̲ ≤ w̄ (Assumption 4).

    Attributes
    ----------
    calA0, calA1, calA2 : ndarray, shape (2n, 2n)
    calB : ndarray, shape (2n, p)
    calD : ndarray, shape (2n, 2q)
    delta : ndarray, shape (2n,)
        δ = 𝒟 (w̲; w̄).
    lipschitz : ndarray, shape (2n, 2n)
        ℒ = |𝒜1| + |𝒜2|, the entrywise Lipschitz matrix of g.
    kernel : PredictorModel
        The matrices for the kernels of :mod:`ccbook.methods.interval._kernels` ((31) in the closed loops).
    """

    def __init__(self, A0, vertices, B, *, D, w_lo, w_hi):
        self.A0 = require_metzler("A0", as_square("A0", A0))
        n = self.A0.shape[0]
        V = np.asarray(vertices, dtype=float)
        if V.ndim != 3 or V.shape[1:] != (n, n) or not np.all(np.isfinite(V)):
            raise InvalidInput("vertices", vertices, f"must be a finite array of shape (N, {n}, {n})")
        self.B = as_matrix("B", B, (n, None))
        self.D = as_matrix("D", D, (n, None))
        q = self.D.shape[1]
        self.w_lo = as_vector("w_lo", w_lo, q)
        self.w_hi = as_vector("w_hi", w_hi, q)
        if np.any(self.w_lo > self.w_hi):
            raise InvalidInput("w_lo", self.w_lo, f"must be ≤ w_hi = {self.w_hi} elementwise (Assumption 4)")
        self.n, self.p, self.q = n, self.B.shape[1], q
        self.vertices = V
        self.dA_plus = sum(pos(Aj) for Aj in V)
        self.dA_minus = sum(neg(Aj) for Aj in V)
        Z = np.zeros((n, n))
        self.calA0 = np.block([[self.A0, Z], [Z, self.A0]])
        self.calA1 = np.block([[Z, -self.dA_minus], [Z, self.dA_plus]])
        self.calA2 = np.block([[-self.dA_plus, Z], [self.dA_minus, Z]])
        self.calB = np.vstack([self.B, self.B])
        Dp, Dn = pos(self.D), neg(self.D)
        self.calD = np.block([[Dp, -Dn], [-Dn, Dp]])
        self.delta = self.calD @ np.concatenate([self.w_lo, self.w_hi])
        self.lipschitz = np.abs(self.calA1) + np.abs(self.calA2)
        self.kernel = PredictorModel(
            *(np.ascontiguousarray(a) for a in (self.calA0, self.calA1, self.calA2, self.calB, self.delta))
        )

    def g(self, z) -> np.ndarray:
        """g(z) = 𝒜1 z⁺ + 𝒜2 z⁻ for z of shape (..., 2n)."""
        z = np.asarray(z, dtype=float)
        return np.maximum(z, 0.0) @ self.calA1.T + np.maximum(-z, 0.0) @ self.calA2.T

    def velocity(self, z, u) -> np.ndarray:
        """ż of (31) at z under the input u: 𝒜0 z + ℬ u + δ + g(z)."""
        z = np.asarray(z, dtype=float)
        return z @ self.calA0.T + np.asarray(u, dtype=float) @ self.calB.T + self.delta + self.g(z)

    def width_matrix(self) -> np.ndarray:
        """A0 + ΔA⁺ + ΔA⁻: the dynamics of the width x̄ − x̲ while the interval contains 0.

        u enters both bounds equally, so no input can shrink the width: the predictor can only
        stay bounded if this matrix is Hurwitz (it is Metzler, so the width then converges).
        """
        return self.A0 + self.dA_plus + self.dA_minus

    def width_abscissa(self) -> float:
        """The largest real part of the eigenvalues of :meth:`width_matrix`."""
        return float(np.max(np.linalg.eigvals(self.width_matrix()).real))

    def sample(self, h: float, u_max, dt: float | None = None) -> SampledPredictor:
        """The sampled predictor (35) for period h, inputs |u| ≤ u_max (and the engine's step dt)."""
        return SampledPredictor(self, h, u_max, dt=dt)


def _aug_expm(blocks: list[list[np.ndarray | None]], h: float) -> np.ndarray:
    m = blocks[0][0].shape[0]
    size = len(blocks) * m
    M = np.zeros((size, size))
    for i, row in enumerate(blocks):
        for j, blk in enumerate(row):
            if blk is not None:
                M[i * m : (i + 1) * m, j * m : (j + 1) * m] = blk
    return expm(M * h)


class SampledPredictor:
    """The sampled interval predictor (35) with exact discretisation and the bound φ̄_k.

    Parameters
    ----------
    predictor : IntervalPredictor
    h : float
        Sampling period.
    u_max : float or array_like, shape (p,)
        Input bound of the plant (used by :meth:`uniform_bound` and by the designs).
    dt : float, optional
        The Euler step of the simulation engine: h/dt must be an integer, and the bound then also
        covers the Euler flow of (31) (see the module notes).

    Attributes
    ----------
    Abar, G : ndarray, shape (2n, 2n)
        Ā0 = e^{𝒜0 h} and 𝒢 = ∫₀ʰ e^{𝒜0 s} ds (one matrix exponential of an augmented matrix).
    Bbar : ndarray, shape (2n, p)
    GA1, GA2 : ndarray, shape (2n, 2n)
        𝒢𝒜1 and 𝒢𝒜2.
    delta_k : ndarray, shape (2n,)
        δ_k = 𝒢 δ (constant w bounds).
    Phi : ndarray, shape (2n, 2n)
        Φ*: |φ_k| ≤ Φ* |c_k| entrywise.
    kernel : SampledModel
        The matrices for the kernels of :mod:`ccbook.methods.interval._kernels` ((35) in the closed loops).
    """

    def __init__(self, predictor: IntervalPredictor, h: float, u_max, *, dt: float | None = None):
        self.ip = predictor
        self.h = as_positive("h", h)
        self.u_max = as_bound("u_max", u_max, predictor.p)
        m = 2 * predictor.n
        eye, Z = np.eye(m), np.zeros((m, m))
        A0, L = predictor.calA0, predictor.lipschitz
        E = _aug_expm([[A0, eye], [Z, Z]], self.h)
        self.Abar, self.G = E[:m, :m], E[:m, m:]
        self.Bbar = self.G @ predictor.calB
        self.GA1 = self.G @ predictor.calA1
        self.GA2 = self.G @ predictor.calA2
        self.delta_k = self.G @ predictor.delta
        Phi = _aug_expm([[A0, L, Z], [Z, A0 + L, eye], [Z, Z, Z]], self.h)[:m, 2 * m :]
        self.dt = None
        if dt is not None:
            self.dt = as_positive("dt", dt)
            steps = self.h / self.dt
            if abs(steps - round(steps)) > 1e-9 * steps:
                raise InvalidInput("dt", dt, f"must divide h = {self.h:g} (h/dt = {steps:.6g})")
            euler = eye + self.dt * A0
            if np.any(euler < 0):
                raise InvalidInput("dt", dt, "is too large: I + dt·𝒜0 must be non-negative")
            M = np.block([[euler, self.dt * L, Z], [Z, euler + self.dt * L, self.dt * eye], [Z, Z, eye]])
            count = int(round(steps))
            Phi_E = np.linalg.matrix_power(M, count)[:m, 2 * m :]
            G_E = np.linalg.matrix_power(np.block([[euler, self.dt * eye], [Z, eye]]), count)[:m, m:]
            Phi = np.maximum(Phi, Phi_E + np.abs(G_E - self.G))
        self.Phi = Phi
        self._sign = np.concatenate([-np.ones(predictor.n), np.ones(predictor.n)])
        self.kernel = SampledModel(
            predictor.kernel,
            *(np.ascontiguousarray(a) for a in (self.Abar, self.Bbar, self.G, self.delta_k, self.Phi)),
        )

    @property
    def n(self) -> int:
        """State dimension of the plant (the predictor has 2n)."""
        return self.ip.n

    def phi_bar(self, z, u) -> np.ndarray:
        """φ̄_k = (−(Φ*|c|)_lower, (Φ*|c|)_upper) at (ẑ_k, u_k), shape (2n,) (or (..., 2n))."""
        return self._sign * (np.abs(self.ip.velocity(z, u)) @ self.Phi.T)

    def d(self, z, u) -> np.ndarray:
        """d_k = δ_k + φ̄_k."""
        return self.delta_k + self.phi_bar(z, u)

    def step(self, z, u) -> np.ndarray:
        """ẑ_{k+1} of (35) from ẑ_k = z under u_k = u."""
        z = np.asarray(z, dtype=float)
        u = np.asarray(u, dtype=float)
        return z @ self.Abar.T + u @ self.Bbar.T + self.d(z, u) + self.ip.g(z) @ self.G.T

    def run(self, z0, inputs) -> np.ndarray:
        """ẑ_0, …, ẑ_N under the inputs u_0, …, u_{N−1} (shape (N, p)); returns shape (N+1, 2n)."""
        out = [np.asarray(z0, dtype=float)]
        for u in np.atleast_2d(np.asarray(inputs, dtype=float)):
            out.append(self.step(out[-1], u))
        return np.array(out)

    def pattern(self, z, u) -> tuple[np.ndarray, np.ndarray]:
        """The sign region of (z, u): (z ≥ 0, c(z, u) ≥ 0) as two boolean vectors of length 2n."""
        z = np.asarray(z, dtype=float)
        return z >= 0, self.ip.velocity(z, u) >= 0

    def affine_piece(self, sz, sc) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(F, H, e, C) of (35) on the region with sign(z) = sz and sign(c) = sc (booleans).

        There ẑ_{k+1} = F ẑ_k + H u_k + e exactly, and the velocity is c = C ẑ_k + ℬ u_k + δ
        (C = 𝒜0 + G_s); the MPC keeps its predictions inside such regions.
        """
        ip = self.ip
        s = np.asarray(sz, dtype=float)
        Gs = ip.calA1 * s - ip.calA2 * (1.0 - s)
        C = ip.calA0 + Gs
        PhiS = (self._sign[:, None] * self.Phi) * np.where(sc, 1.0, -1.0)
        F = self.Abar + self.G @ Gs + PhiS @ C
        H = self.Bbar + PhiS @ ip.calB
        e = self.delta_k + PhiS @ ip.delta
        return F, H, e, C

    def uniform_bound(self, z_lo, z_hi) -> np.ndarray:
        """Sup of Φ*|c| over the box z_lo ≤ z ≤ z_hi and |u| ≤ u_max, shape (2n,): a constant φ_max.

        Each velocity component is a sum of one-variable piecewise-linear terms (kink at 0), so its
        extremes over the box are found coordinate by coordinate at {z_lo, 0, z_hi}: exact.
        """
        ip = self.ip
        m = 2 * ip.n
        lo = as_vector("z_lo", z_lo, m)
        hi = as_vector("z_hi", z_hi, m)
        top = ip.delta + np.abs(ip.calB) @ self.u_max
        bottom = ip.delta - np.abs(ip.calB) @ self.u_max
        for j in range(m):
            pts = np.zeros((3, m))
            pts[:, j] = [lo[j], min(max(0.0, lo[j]), hi[j]), hi[j]]
            vals = pts @ ip.calA0.T + ip.g(pts)
            top = top + vals.max(axis=0)
            bottom = bottom + vals.min(axis=0)
        return self.Phi @ np.maximum(np.abs(top), np.abs(bottom))
