"""The falsification hook of ``ip-example`` (chapter 4): the sampled interval loop as a BatchModel.

The certificate lives in predictor coordinates, so the state of a run carries both: X = (x, z, ẑ_R),

- x ∈ Rⁿ, the true plant ẋ₁ = −x₁ + (1 + c12 x₁)x₂ + w, ẋ₂ = (c21 x₁ − 1)x₂ + u + w (the case's plant
  kernel), integrated by the harness (Euler at dt, or the RK4 reference) beside
- z ∈ R²ⁿ, the interval (x̲, x̄) the controller reports: the continuous predictor (31) (its kernel,
  :func:`ccbook.methods.interval._kernels.velocity`) under the held u_k, restarted at every sample
  t_k = kh from the sampled predictor's ẑ_k by the law's ``jump``;
- ẑ_R ∈ R²ⁿ, ẑ_k held over the period once the predictor has entered ℛ (zero before), so that the
  monitor's level ẑ_RᵀRẑ_R is V(ẑ_k) at the samples.

The plant is :class:`PredictedPlant`; the law is the case's switched controller itself
(:mod:`ccbook.methods.interval._law`, ``restart`` 1). It runs (35) from each run's ẑ_0 and never reads x
or w, so the predictor sequence of a run is fixed by its ẑ_0: for the runs from the design's z0 (outside
ℛ) the inputs of the MPC phase are computed once, in Python, by the controller
(:meth:`~ccbook.methods.interval._controller.IntervalPredictorController.prepare`), and every such run
replays them, the switched law's own (37) taking over inside ℛ; runs from ẑ_0 ∈ ℛ run under (37). A run
whose predictor leaves ℛ, where no MPC input was computed, stays under (37): the MPC is not vectorised.

The theorem's conclusions, as the monitor (:class:`IntervalMonitor`) checks them:

- ``enclosure`` (a further check): x̲ ≤ x ≤ x̄ at every step and sub-step and at every restart
  (x(t_k) ∈ [ẑ_k]); the value is 1 + max_i max(x̲_i − x_i, x_i − x̄_i)/x̄_bar,i;
- ``state``: x in the box 𝒳 and the interval in 𝒳 (r_i z ≤ 1, at the samples and between them);
- ``input``: |û| ≤ u_max for the commanded û of (37) before the controller's clip (Assumption 5;
  the MPC's own u during the hand-over): the law's signals ``u_hat``; plant and predictor receive
  the clipped input;
- ``level``: V(ẑ_k) ≤ 1 at every sample from the entry into ℛ on (invariance).

The plant and the interval are integrated side by side by the harness: with Euler at dt the interval
is the one the case's controller reports, step for step (the comparison argument of
:mod:`ccbook.methods.interval._controller` holds for that pair); with the RK4 reference it is the exact
flow of (31), which encloses the exact plant. ẑ_k itself comes from (35) in the law, from neither.

Starts: ẑ_0 on ∂ℛ (genuine intervals, x̲ ≤ x̄) with x(0) on the boundary of [ẑ_0] (a vertex, or a
point of a facet), and the design's (x0, z0) (the hand-over certifies every x(0) ∈ [z0]; the
harness's ``x0`` start draws the design's x0 alone). Disturbances: the harness's five kinds with
w = (w̲ + w̄)/2 + W, |W| ≤ (w̄ − w̲)/2, so every extreme is w̲ or w̄; the greedy kind pushes x towards
the nearest face of its interval (w moves x only: the predictor does not depend on it).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel
from ccbook.loops._monitors import largest_face
from ccbook.methods.interval._kernels import PredictorModel, velocity
from ccbook.methods.interval._law import IN_R
from ccbook.methods.interval._safe_set import interval_faces
from ccbook.sim._controllers import quadratic
from ccbook.sim._kernels import KernelPlant, kernel, rhs

__all__ = [
    "ip_model",
    "PredictedPlant",
    "PredictedModel",
    "IntervalMonitor",
    "interval_boundary",
    "IN_R",
    "MAX_SAMPLES",
]

#: most samples of a horizon (each may cost an MPC solve in the shared sequence)
MAX_SAMPLES = 5000
_ROUNDS = 64


@kernel
def predicted_rhs(plant, t, x, u, w, dx):
    """(ẋ, ż, 0): the plant's own kernel on x, (31) on z under the same u; ẑ_R is held."""
    inner, ip, n = plant.plant, plant.ip, plant.n
    rhs(inner, t, x[:n], u, w, dx[:n])
    velocity(ip, x[n : 3 * n], u, dx[n : 3 * n])
    for i in range(3 * n, 5 * n):
        dx[i] = 0.0


class PredictedModel(NamedTuple):
    """The numbers of :class:`PredictedPlant`: the plant's kernel, (31)'s and the plant's n."""

    plant: tuple
    ip: PredictorModel
    n: int
    rhs = predicted_rhs


class PredictedPlant(KernelPlant):
    """A plant and its interval predictor (31) side by side: the state X = (x, z, ẑ_R) (module notes).

    Parameters
    ----------
    plant : KernelPlant
        The true plant (n states, p inputs, q disturbances).
    predictor : IntervalPredictor
        (31) for that plant (2n states, the same p inputs).
    """

    def __init__(self, plant: KernelPlant, predictor):
        self.n, self.p, self.q = 5 * plant.n, plant.p, plant.q
        self.kernel = PredictedModel(plant.kernel, predictor.kernel, plant.n)


@kernel
def interval_checks(mon, t, x, sig, out):
    """Level ẑ_RᵀRẑ_R, max_i b_i X (x and the interval in 𝒳) and the enclosure (module notes)."""
    R, b, x_bar = mon.R, mon.b, mon.x_bar
    n = x_bar.shape[0]
    out[0] = quadratic(R, x[3 * n :])
    out[1] = largest_face(b, x)
    worst = -np.inf
    for i in range(n):
        worst = max(worst, (x[n + i] - x[i]) / x_bar[i], (x[i] - x[2 * n + i]) / x_bar[i])
    out[2] = 1.0 + worst


@kernel
def interval_input(mon, u, sig):
    """max_j |û_j| / u_max,j for the commanded û (the law's signals ``u_hat``, after interval and mode)."""
    u_max = mon.u_max
    first = 2 * mon.x_bar.shape[0] + 1
    top = 0.0
    for j in range(u_max.shape[0]):
        top = max(top, abs(sig[first + j]) / u_max[j])
    return top


@kernel
def interval_greedy(mon, t, x, sig, g):
    """+1 (w pushes x up) where x is nearer the upper face of its interval than the lower, else −1."""
    x_bar = mon.x_bar
    n = x_bar.shape[0]
    up, down = np.inf, np.inf
    for i in range(n):
        up = min(up, (x[2 * n + i] - x[i]) / x_bar[i])
        down = min(down, (x[i] - x[n + i]) / x_bar[i])
    sign = 1.0 if up < down else -1.0
    for j in range(g.shape[0]):
        g[j] = sign


class IntervalMonitor(NamedTuple):
    """ℛ's R (2n, 2n), the faces b (k, 5n) of x and of the interval, x̄ (n,) and u_max (p,)."""

    R: np.ndarray
    b: np.ndarray
    x_bar: np.ndarray
    u_max: np.ndarray
    checks = interval_checks
    input = interval_input
    greedy = interval_greedy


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


def ip_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of :mod:`ccbook.studies.falsification` for ``ip-example`` (module notes)."""
    sampled = case.sampled(setting)
    if setting["t_final"] / sampled.h > MAX_SAMPLES:
        raise InvalidInput("t_final", setting["t_final"], f"must be at most {MAX_SAMPLES} periods h")
    n = sampled.n
    law = case._controller(design, setting, "switched")
    # the MPC's inputs from z0, replayed by the runs from z0 (one period more: the refined runs' steps)
    law.prepare(setting["t_final"] + sampled.h, setting["dt"])
    R = np.ascontiguousarray(design.matrices["R"], dtype=float)
    box = case.polytope(setting).b
    b = np.zeros((box.shape[0] * 2, 5 * n))
    b[: box.shape[0], :n] = box
    b[box.shape[0] :, n : 3 * n] = interval_faces(case.polytope(setting))
    monitor = IntervalMonitor(
        R, b, np.asarray(setting["x_bar"], dtype=float), np.asarray(sampled.u_max, dtype=float)
    )

    def starts(rng, count):
        Z = interval_boundary(R, rng, count)
        return np.hstack([_plant_points(Z, rng), Z, Z])

    z0 = np.asarray(setting["z0"], float)
    held = z0 if float(z0 @ R @ z0) <= 1.0 + IN_R else np.zeros_like(z0)
    return BatchModel(
        name=case.name,
        x0=np.concatenate([np.asarray(setting["x0"], float), z0, held]),
        starts=starts,
        b=b,
        plants=(PredictedPlant(case.plant(setting), sampled.ip),),
        law=law.restarting,
        monitor=monitor,
        w_bound=np.array([0.5 * (setting["w_hi"] - setting["w_lo"])]),
        w_offset=np.array([0.5 * (setting["w_lo"] + setting["w_hi"])]),
        dt=setting["dt"],
        t_final=setting["t_final"],
        checks=("enclosure",),
        setting=dict(setting),
    )
