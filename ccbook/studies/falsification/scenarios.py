"""The adversarial scenarios of the falsification harness: initial states, disturbances, parameters.

Run ``i`` of seed ``s`` draws everything from ``numpy.random.default_rng([s, i])``, so a run is
reproduced from its id ``"s:i"`` alone (with the same case setting), whatever the number of runs.

Initial states cycle over three kinds: the design's x(0); a random point on the boundary of the set
of initial states the theorem covers (the hook's ``starts``); an extreme point of that set ∩ the
state constraints (the support points in the directions ±e_i and ±(1, ±1, ...), pulled back into the
constraints). Disturbances cycle over five kinds, all at the bound |w_j| = w_max: constant +w_max,
constant −w_max, bang-bang with exponential switching intervals (mean τ log-uniform in
[0.02, 2] s), the greedy worst case w = w_max sign(Dᵀ R x) (the sign that raises xᵀRx, hence V,
fastest; or the model's own ``greedy`` signs), and sinusoids w_max sin(ωt + φ) with ω log-uniform in
[0.1, 60] rad/s. Each run takes one extreme of the uncertain parameters at random.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ccbook.loops.model import BatchModel

__all__ = ["Scenarios", "draw", "extreme_points", "START_KINDS", "DIST_KINDS"]

START_KINDS = ("x0", "boundary", "extreme")
DIST_KINDS = ("constant+", "constant-", "bang-bang", "greedy", "sinusoid")
_SWITCHES = 64
_POOL = 4000


@dataclass(frozen=True)
class Scenarios:
    """The scenario table, one row per run.

    ``index``, ``start`` and ``dist`` kinds, ``X0`` (runs, n), the disturbance's ``sign0`` (runs, q),
    ``switch`` times (runs, q, 64), ``omega`` and ``phase`` (runs, q), ``theta`` (runs, m) and the index
    of that extreme of the uncertain parameters, ``plant`` (runs,).
    """

    seed: int
    index: np.ndarray
    start: np.ndarray
    dist: np.ndarray
    X0: np.ndarray
    sign0: np.ndarray
    switch: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    theta: np.ndarray
    plant: np.ndarray

    def describe(self, row: int) -> dict:
        """The scenario of one row, JSON-ready."""
        out = {
            "id": f"{self.seed}:{int(self.index[row])}",
            "start": START_KINDS[self.start[row]],
            "x0": self.X0[row].tolist(),
            "disturbance": DIST_KINDS[self.dist[row]],
            "theta": self.theta[row].tolist(),
        }
        if DIST_KINDS[self.dist[row]] == "sinusoid":
            out["omega"] = self.omega[row].tolist()
        return out

    def take(self, rows) -> Scenarios:
        """The sub-table of ``rows``."""
        return Scenarios(self.seed, *(getattr(self, k)[rows] for k in _FIELDS))


_FIELDS = ("index", "start", "dist", "X0", "sign0", "switch", "omega", "phase", "theta", "plant")


def extreme_points(model: BatchModel, seed: int) -> np.ndarray:
    """Support points of the start set in ±e_i and ±(1, ±1, …) directions, inside the constraints."""
    n = model.n
    pool = model.starts(np.random.default_rng([seed, 0, 0]), _POOL)
    dirs = [np.eye(n)[i] * s for i in range(n) for s in (1.0, -1.0)]
    dirs += [np.array(signs) for signs in itertools.product((1.0, -1.0), repeat=n)]
    points = []
    for d in dirs:
        x = pool[np.argmax(pool @ d)]
        top = float(np.max(model.b @ x)) if model.b.size else 0.0
        points.append(x / top if top > 1.0 else x)
    return np.array(points)


def draw(model: BatchModel, seed: int, indices) -> Scenarios:
    """The scenarios of the runs ``indices`` of ``seed`` (module notes)."""
    indices = np.asarray(indices, dtype=int)
    runs, q = indices.size, model.q
    m = len(model.thetas[0]) if model.thetas else 0
    extremes = extreme_points(model, seed)
    start = indices % len(START_KINDS)
    dist = (indices // len(START_KINDS)) % len(DIST_KINDS)
    X0 = np.empty((runs, model.n))
    sign0 = np.empty((runs, q))
    switch = np.empty((runs, q, _SWITCHES))
    omega = np.empty((runs, q))
    phase = np.empty((runs, q))
    theta = np.zeros((runs, m))
    plant = np.zeros(runs, dtype=np.int64)
    for row, i in enumerate(indices):
        rng = np.random.default_rng([seed, int(i)])
        kind = START_KINDS[start[row]]
        if kind == "x0":
            X0[row] = model.x0
        elif kind == "boundary":
            X0[row] = model.starts(rng, 1)[0]
        else:
            X0[row] = extremes[rng.integers(len(extremes))]
        sign0[row] = rng.choice((-1.0, 1.0), q)
        mean = np.exp(rng.uniform(np.log(0.02), np.log(2.0), (q, 1)))
        switch[row] = np.cumsum(rng.exponential(1.0, (q, _SWITCHES)) * mean, axis=1)
        omega[row] = np.exp(rng.uniform(np.log(0.1), np.log(60.0), q))
        phase[row] = rng.uniform(0.0, 2 * np.pi, q)
        if m:
            plant[row] = rng.integers(len(model.thetas))
            theta[row] = model.thetas[plant[row]]
    sign0[dist == DIST_KINDS.index("constant+")] = 1.0
    sign0[dist == DIST_KINDS.index("constant-")] = -1.0
    return Scenarios(seed, indices, start, dist, X0, sign0, switch, omega, phase, theta, plant)
