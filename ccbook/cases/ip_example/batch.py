"""The falsification hook of ``ip-example`` (chapter 4): the sampled interval loop as a BatchModel.

The certificate lives in predictor coordinates, so the state of a run carries both: X = (x, z, ẑ_R),

- x ∈ Rⁿ, the true plant ẋ₁ = −x₁ + (1 + c12 x₁)x₂ + w, ẋ₂ = (c21 x₁ − 1)x₂ + u + w, integrated by the
  harness (Euler at dt, or the RK4 reference) from its own equations, never from the predictor;
- z ∈ R²ⁿ, the interval (x̲, x̄) the controller reports: the continuous predictor (31) under the held
  u_k, restarted at every sample t_k = kh from the sampled predictor's ẑ_k (the law's ``jump``);
- ẑ_R ∈ R²ⁿ, ẑ_k held over the period once the predictor has entered ℛ (zero before), so that the
  harness's level xᵀRx is V(ẑ_k) = ẑ_kᵀX1⁻¹ẑ_k/ρ at the samples.

The law (:class:`BatchIntervalLaw`) runs (35) from each run's ẑ_0 and never reads x or w, so the
predictor sequence of a run is fixed by its ẑ_0: runs from the design's z0 (outside ℛ) share one
sequence, that of the case's own switched controller (MPC until the hand-over, then (37)), stepped
once and replayed; runs from ẑ_0 ∈ ℛ are stepped together under (37). A run whose predictor leaves ℛ
(the ``level`` violation) stays under (37): the MPC is not vectorised.

The theorem's conclusions, as the harness checks them:

- ``enclosure`` (a further check): x̲ ≤ x ≤ x̄ at every step and sub-step and at every restart
  (x(t_k) ∈ [ẑ_k]); the value is 1 + max_i max(x̲_i − x_i, x_i − x̄_i)/x̄_bar,i;
- ``state``: x in the box 𝒳 and the interval in 𝒳 (r_i z ≤ 1, at the samples and between them);
- ``input``: |û| ≤ u_max for the commanded û of (37) before the controller's clip (Assumption 5;
  the MPC's own u during the hand-over); plant and predictor receive the clipped input;
- ``level``: V(ẑ_k) ≤ 1 at every sample from the entry into ℛ on (invariance).

The plant and the interval are integrated side by side by the harness: with Euler at dt the interval
is the one the case's controller reports, step for step (the comparison argument of
:mod:`ccbook.methods.interval.controller` holds for that pair); with the RK4 reference it is the exact
flow of (31), which encloses the exact plant. ẑ_k itself comes from (35) in the law, from neither.

Starts: ẑ_0 on ∂ℛ (genuine intervals, x̲ ≤ x̄) with x(0) on the boundary of [ẑ_0] (a vertex, or a
point of a facet), and the design's (x0, z0) (the hand-over certifies every x(0) ∈ [z0]; the
harness's ``x0`` start draws the design's x0 alone). Disturbances: the harness's five kinds with
w = (w̲ + w̄)/2 + W, |W| ≤ (w̄ − w̲)/2, so every extreme is w̲ or w̄; the greedy kind pushes x towards
the nearest face of its interval (w moves x only: the predictor does not depend on it).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design
from ccbook.methods.interval.safe_set import interval_faces
from ccbook.sim.batch import BatchModel, clip

__all__ = ["ip_model", "BatchIntervalLaw", "SharedSequence", "interval_boundary", "IN_R", "MAX_SAMPLES"]

#: ẑ counts as inside ℛ when V(ẑ) ≤ 1 + IN_R (the harness's level tolerance)
IN_R = 1e-9
#: most samples of a horizon (each may cost an MPC solve in the shared sequence)
MAX_SAMPLES = 5000
_ROUNDS = 64


class SharedSequence:
    """The predictor sequence of the case's switched controller from z0, stepped once, extended on demand.

    ``z[k]``, the applied ``u[k]`` and the commanded ``command[k]`` ((37) before its clip at the
    feedback samples, the MPC's u at the others) of sample k; x is never passed (the law measures
    nothing), as in :func:`ccbook.methods.interval.handover.handover_checks`.
    """

    def __init__(self, law, feedback):
        self.law, self.feedback = law, feedback
        self.z, self.u, self.command = [], [], []
        law.reset()

    def at(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ẑ_k, u_k, û_k) of sample k."""
        zero = tuple(0.0 for _ in range(self.law.sampled.n))
        while len(self.z) <= k:
            self.law(len(self.z) * self.law.sampled.h, zero)
            z, u = self.law.log["z"][-1], self.law.log["u"][-1]
            fb = self.law.log["mode"][-1] == 1.0
            self.z.append(z)
            self.u.append(u)
            self.command.append(self.feedback(z[None, :])[0] if fb else u)
        return self.z[k], self.u[k], self.command[k]


class BatchIntervalLaw:
    """The switched law (36) for many runs, from the ẑ_0 in each row of X (module notes).

    Parameters
    ----------
    sampled : SampledPredictor
    design : Design
        Gains K0, K1, K2, S1 and ℛ (``R`` = X1⁻¹/ρ).
    shared : SharedSequence
        The sequence from the design's z0 (the only ẑ_0 outside ℛ the hand-over certifies).
    step : float
        The harness's step; h must be a multiple of it.
    """

    updated = None

    def __init__(self, sampled, design: Design, shared: SharedSequence, step: float):
        self.sampled, self.shared, self.n = sampled, shared, sampled.n
        m = design.matrices
        self.Kt = [np.asarray(m[k], float).T for k in ("K0", "K1", "K2", "S1")]
        self.R, self.z0 = m["R"], np.asarray(shared.law.z0, float)
        self.h, self.tol = sampled.h, 1e-9 * sampled.h
        count = sampled.h / step
        if abs(count - round(count)) > 1e-9 * count:
            raise InvalidInput("dt", step, f"must divide h = {sampled.h:g}")

    def feedback(self, Z) -> np.ndarray:
        """û of (37) for every row of Z (runs, 2n), before the clip: (runs, p) (four fixed-point steps)."""
        K0, K1, K2, S1 = self.Kt
        base = Z @ K0 + np.maximum(Z, 0.0) @ K1 + np.maximum(-Z, 0.0) @ K2
        U = base + self.sampled.delta_k @ S1
        for _ in range(4):
            U = base + self.sampled.d(Z, U) @ S1
        return U

    def level(self, Z) -> np.ndarray:
        """V(ẑ)/ρ per row."""
        return np.einsum("ij,ij->i", Z @ self.R, Z)

    def reset(self, X0) -> None:
        """Take ẑ_0 from X0; rows outside ℛ must start at the design's z0 (they replay its sequence)."""
        n = self.n
        self.Z = np.array(X0[:, n : 3 * n], dtype=float)
        outside = self.level(self.Z) > 1.0 + IN_R
        if outside.any() and not np.allclose(self.Z[outside], self.z0, rtol=0.0, atol=1e-12):
            raise InvalidInput("X0", self.Z[outside][0], f"ẑ_0 outside ℛ must be the design's z0 = {self.z0}")
        self.rows, self.entered = np.flatnonzero(outside), ~outside
        self.U = np.zeros((X0.shape[0], self.sampled.ip.p))
        self.k, self.next_t = 0, 0.0

    def jump(self, t: float, X):
        """At a sample: ẑ_k by (35), the interval restarted there, ẑ_R updated; None between samples."""
        if t < self.next_t - self.tol:
            return None
        n, k = self.n, self.k
        if k:
            self.Z = self.sampled.step(self.Z, clip(self.U, self.sampled.u_max))
        command = self.feedback(self.Z)
        if self.rows.size:
            z, _, u = self.shared.at(k)
            self.Z[self.rows] = z
            command[self.rows] = u
        self.entered |= self.level(self.Z) <= 1.0 + IN_R
        self.U = command
        self.k, self.next_t = k + 1, (k + 1) * self.h
        out = X.copy()
        out[:, n : 3 * n] = self.Z
        out[:, 3 * n :] = np.where(self.entered[:, None], self.Z, 0.0)
        return out

    def __call__(self, t, X) -> np.ndarray:
        """The held û_k, shape (runs, p)."""
        return self.U


def interval_boundary(R, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` points ẑ = (x̲, x̄) of ∂ℛ (R diagonal) with x̲ ≤ x̄, shape (count, 2n); bounded rejection."""
    r = 1.0 / np.sqrt(np.diag(R))
    n, found = r.size // 2, []
    for _ in range(_ROUNDS):
        Y = rng.standard_normal((8 * count + 8, r.size))
        Z = Y / np.linalg.norm(Y, axis=1)[:, None] * r
        found.append(Z[np.all(Z[:, :n] <= Z[:, n:], axis=1)])
        if sum(len(f) for f in found) >= count:
            return np.vstack(found)[:count]
    raise InvalidInput("R", np.diag(R), f"∂ℛ has too few genuine intervals (x̲ ≤ x̄) in {_ROUNDS} rounds")


def _plant_points(Z, rng) -> np.ndarray:
    """x(0) on the boundary of [x̲, x̄] per row: a vertex, or (half the rows) a point of a random facet."""
    n = Z.shape[1] // 2
    lo, hi = Z[:, :n], Z[:, n:]
    x = np.where(rng.random(lo.shape) < 0.5, lo, hi)
    inner = rng.uniform(lo, hi)
    free = (rng.integers(0, n, len(Z))[:, None] == np.arange(n)) & (rng.random((len(Z), 1)) < 0.5)
    return np.where(free, inner, x)


def _rate_matrix(plant, ip, size, mid):
    """M, c: the (x, z) rates are [x, z, z⁺, σ(u), W] M + c but for the products x₁x₂ (M: (3n + p + q, size)).

    The plant's columns come from the plant's own A0, B, D (:class:`ccbook.sim.plants.BilinearPlant`),
    the predictor's from (31), with 𝒜1 z⁺ + 𝒜2 z⁻ = −𝒜2 z + (𝒜1 + 𝒜2) z⁺; w = mid + W.
    """
    n, m, p = ip.n, 2 * ip.n, ip.p
    M = np.zeros((n + 2 * m + p + plant.q, size))
    M[:n, :n] = plant.A0.T
    M[n : n + m, n : n + m] = (ip.calA0 - ip.calA2).T
    M[n + m : n + 2 * m, n : n + m] = (ip.calA1 + ip.calA2).T
    M[n + 2 * m : n + 2 * m + p, :n], M[n + 2 * m : n + 2 * m + p, n : n + m] = plant.B.T, ip.calB.T
    M[n + 2 * m + p :, :n] = plant.D.T
    c = np.zeros(size)
    c[n : n + m] = ip.delta
    c[:n] = mid * plant.D.sum(axis=1)
    return M, c


def ip_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of the falsification harness for ``ip-example`` (module notes)."""
    sampled = case.sampled(setting)
    if setting["t_final"] / sampled.h > MAX_SAMPLES:
        raise InvalidInput("t_final", setting["t_final"], f"must be at most {MAX_SAMPLES} periods h")
    ip, n = sampled.ip, sampled.n
    u_max, x_bar = np.asarray(sampled.u_max, float), np.asarray(setting["x_bar"], float)
    mid, half = 0.5 * (setting["w_lo"] + setting["w_hi"]), 0.5 * (setting["w_hi"] - setting["w_lo"])
    R = design.matrices["R"]
    shared = SharedSequence(case.controller(design, setting, "switched"), None)
    probe = BatchIntervalLaw(sampled, design, shared, setting["dt"])
    shared.feedback = probe.feedback
    size = 5 * n
    box = case.polytope(setting).b
    b = np.zeros((box.shape[0] * 2, size))
    b[: box.shape[0], :n] = box
    b[box.shape[0] :, n : 3 * n] = interval_faces(case.polytope(setting))
    Rx = np.zeros((size, size))
    Rx[3 * n :, 3 * n :] = R

    plant = case.plant(setting)
    M, c = _rate_matrix(plant, ip, size, mid)
    products = np.array([plant.c12, plant.c21])
    lo_u, hi_u = -u_max, u_max

    def rhs(X, U, W, theta):
        """(x, z) rates in one product (:func:`_rate_matrix`), then the plant's c12 x₁x₂ and c21 x₁x₂."""
        Z = X[:, n : 3 * n]
        F = np.concatenate(
            (X[:, : 3 * n], np.maximum(Z, 0.0), np.minimum(np.maximum(U, lo_u), hi_u), W), axis=1
        )
        out = F @ M
        out += c
        out[:, :n] += (X[:, 0] * X[:, 1])[:, None] * products
        return out

    def enclosure(X):
        x, lo, hi = X[:, :n], X[:, n : 2 * n], X[:, 2 * n : 3 * n]
        return 1.0 + np.max(np.maximum(lo - x, x - hi) / x_bar, axis=1)

    def greedy(X):
        x, lo, hi = X[:, :n], X[:, n : 2 * n], X[:, 2 * n : 3 * n]
        up = np.min((hi - x) / x_bar, axis=1) < np.min((x - lo) / x_bar, axis=1)
        return np.where(up, 1.0, -1.0)[:, None]

    def starts(rng, count):
        Z = interval_boundary(R, rng, count)
        return np.hstack([_plant_points(Z, rng), Z, Z])

    z0 = np.asarray(setting["z0"], float)
    held = z0 if float(z0 @ R @ z0) <= 1.0 + IN_R else np.zeros_like(z0)
    return BatchModel(
        name=case.name,
        x0=np.concatenate([np.asarray(setting["x0"], float), z0, held]),
        R=Rx,
        starts=starts,
        b=b,
        u_max=u_max,
        D=np.vstack([plant.D, np.zeros((4 * n, plant.q))]),
        w_max=half,
        rhs=rhs,
        controller=lambda runs, step: BatchIntervalLaw(sampled, design, shared, step),
        dt=setting["dt"],
        t_final=setting["t_final"],
        checks={"enclosure": enclosure},
        greedy=greedy,
        setting=dict(setting),
    )
