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

The boundary runs with a constant disturbance (two in fifteen) are **aimed** instead (:func:`aim`):
once per attack, :data:`AIM_POINTS` points of the boundary (at instants drawn in [0, start_span) when
the model's loop moves with time, ``starts_at``), each with every corner of the disturbance box
(w = offset + bound ⊙ s, s ∈ {−1, 1}^q, kind ``corner``) and every extreme plant, are stepped once by
the case's own engine; they are ranked by the rate of the level over that step, (V(dt) − V(0))/dt =
V̇(0) + O(dt) (V̇ = 2 xᵀR ẋ under the applied law), and the k-th aimed run starts at the k-th fastest
outward one (modulo :data:`AIM_TOP`). The other runs draw exactly what they drew without aiming.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.loops._model import BatchModel
from ccbook.studies.falsification._runner import integrate

__all__ = [
    "Scenarios",
    "aim",
    "draw",
    "referenced",
    "extreme_points",
    "START_KINDS",
    "DIST_KINDS",
    "AIM_POINTS",
    "MAX_AIM",
]

START_KINDS = ("x0", "boundary", "extreme", "aimed")
DIST_KINDS = ("constant+", "constant-", "bang-bang", "greedy", "sinusoid", "corner")
_CYCLE = (3, 5)  # the start and disturbance kinds runs cycle over (aimed and corner replace some)
_SWITCHES = 64
_POOL = 4000
#: Candidate points of an aimed attack (fewer if corners × plants would pass :data:`MAX_AIM`).
AIM_POINTS = 1024
#: Largest number of candidates (points × corners × plants) an attack aims with.
MAX_AIM = 32_768
#: The fastest outward candidates the aimed runs go through, in order.
AIM_TOP = 256
_AIM_MIN = 64


@dataclass(frozen=True)
class Scenarios:
    """The scenario table, one row per run.

    ``index``, ``start`` and ``dist`` kinds, ``X0`` (runs, n), the disturbance's ``sign0`` (runs, q),
    ``switch`` times (runs, q, 64), ``omega`` and ``phase`` (runs, q), ``theta`` (runs, m) and the index
    of that extreme of the uncertain parameters, ``plant`` (runs,), the start instant ``t0`` (runs,).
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
    t0: np.ndarray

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
        if START_KINDS[self.start[row]] == "aimed":
            out.update(t0=float(self.t0[row]), signs=self.sign0[row].tolist())
        return out

    def take(self, rows) -> Scenarios:
        """The sub-table of ``rows``."""
        return Scenarios(self.seed, *(getattr(self, k)[rows] for k in _FIELDS))


_FIELDS = ("index", "start", "dist", "X0", "sign0", "switch", "omega", "phase", "theta", "plant", "t0")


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


def aim(model: BatchModel, seed: int) -> tuple[Scenarios, np.ndarray]:
    """The candidates of the aimed starts of ``seed``, fastest outward first, and their rates (module notes).

    Parameters
    ----------
    model : BatchModel
    seed : int
        The candidates come from ``default_rng([seed, 0, 1])``: the same for every run of the attack.

    Returns
    -------
    Scenarios
        At most :data:`AIM_TOP` rows (start ``aimed``, disturbance ``corner``), sorted by rate.
    ndarray, shape (rows,)
        Their rates (V(dt) − V(0))/dt, clipped below at 0 (an inward candidate has rate 0).
    """
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=model.q)), float).reshape(
        2**model.q, model.q
    )
    per_point = len(corners) * len(model.plants)
    if per_point * _AIM_MIN > MAX_AIM:
        raise InvalidInput(
            "disturbances",
            model.q,
            f"× {len(model.plants)} plants: {per_point} corners a point exceed {MAX_AIM} / {_AIM_MIN}",
        )
    points = min(AIM_POINTS, MAX_AIM // per_point)
    rng = np.random.default_rng([seed, 0, 1])
    if model.starts_at is None:
        t0, X = np.zeros(points), model.starts(rng, points)
    else:
        t0 = rng.integers(0, max(1, int(model.start_span / model.dt)), points) * model.dt
        X = model.starts_at(rng, t0)
    point, plant, corner = (a.ravel() for a in np.indices((points, len(model.plants), len(corners))))
    rows = point.size
    thetas = (
        np.array(model.thetas, float).reshape(len(model.plants), -1) if model.thetas else np.zeros((1, 0))
    )
    cand = Scenarios(
        seed,
        np.arange(rows),
        np.full(rows, START_KINDS.index("aimed")),
        np.full(rows, DIST_KINDS.index("corner")),
        X[point],
        corners[corner],
        np.zeros((rows, model.q, _SWITCHES)),
        np.zeros((rows, model.q)),
        np.zeros((rows, model.q)),
        thetas[plant],
        plant.astype(np.int64),
        t0[point],
    )
    before = integrate(model, cand, t_final=0.0).level
    rate = (integrate(model, cand, t_final=model.dt).level - before) / model.dt
    order = np.argsort(-rate, kind="stable")[:AIM_TOP]
    return cand.take(order), rate[order]


def _rank(indices: np.ndarray) -> np.ndarray:
    """The rank of each aimed run among the aimed runs (two in each block of fifteen): its candidate."""
    return 2 * (indices // (_CYCLE[0] * _CYCLE[1])) + (indices // _CYCLE[0]) % _CYCLE[1]


def referenced(indices, every: int) -> np.ndarray:
    """The positions in ``indices`` of the runs the RK4 reference integrates too (every ``every``-th).

    The runs whose index is a multiple of ``every``, and the aimed runs whose rank among the aimed
    runs is (the fastest outward start first): an aimed run's index is 1 or 4 modulo 15, never a
    multiple of 10, so by index alone the reference would see none. None for ``every`` = 0.
    """
    indices = np.asarray(indices, dtype=int)
    if not every:
        return np.array([], dtype=int)
    aimed = _aimed(indices, indices % _CYCLE[0], (indices // _CYCLE[0]) % _CYCLE[1])
    return np.flatnonzero((indices % every == 0) | (aimed & (_rank(indices) % every == 0)))


def _aimed(indices: np.ndarray, start: np.ndarray, dist: np.ndarray) -> np.ndarray:
    """Which runs are aimed (the boundary ones with a constant disturbance), shape (runs,) of bool."""
    constant = (dist == DIST_KINDS.index("constant+")) | (dist == DIST_KINDS.index("constant-"))
    return (start == START_KINDS.index("boundary")) & constant


def draw(model: BatchModel, seed: int, indices) -> Scenarios:
    """The scenarios of the runs ``indices`` of ``seed`` (module notes)."""
    indices = np.asarray(indices, dtype=int)
    runs, q = indices.size, model.q
    m = len(model.thetas[0]) if model.thetas else 0
    extremes = extreme_points(model, seed)
    start = indices % _CYCLE[0]
    dist = (indices // _CYCLE[0]) % _CYCLE[1]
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
    sc = Scenarios(seed, indices, start, dist, X0, sign0, switch, omega, phase, theta, plant, np.zeros(runs))
    aimed = np.flatnonzero(_aimed(indices, start, dist))
    if aimed.size == 0:
        return sc
    top, _ = aim(model, seed)
    pick = top.take(_rank(indices[aimed]) % top.index.size)
    for name in ("start", "dist", "X0", "sign0", "theta", "plant", "t0"):
        getattr(sc, name)[aimed] = getattr(pick, name)
    return sc
