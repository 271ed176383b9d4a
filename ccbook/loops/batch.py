"""Many closed-loop runs at once, compiled: the falsification harness's integrator.

Every run steps the same kernels as a single simulation (:mod:`ccbook.loops.compiled`): the case's
plant (one of a few, one per extreme of the uncertain parameters), its law, and an adversarial
disturbance drawn per run (:mod:`ccbook.studies.falsification.scenarios` draws them), while a
**monitor** kernel reads off the theorem's conclusions. The runs are independent and numba spreads
them over the cores (one thread per core, each a share of the runs; the compiled loop releases the
GIL).

The scheme (:func:`attack`), per run: at t_k = k dt the law may restart part of the state (``jump``)
and then sends u_k, held over the step; the plant is integrated over [t_k, t_k + dt] by ``substeps``
sub-steps of length h, each with w evaluated at its start and held over it, by explicit Euler
(``substeps = 1``: the case's own engine) or by classical RK4 (the reference, ten sub-steps of dt/10).
After every sub-step (and every restart) the monitor's ``checks`` are taken; after every law call its
``input``; sends closer than h_min are measured. A run whose state leaves |x_i| < 1e8 (or becomes NaN)
stops there and is marked diverged.

The monitor protocol (a NamedTuple class, as the kernels of :mod:`ccbook.sim.kernels`):

- ``checks(mon, t, x, sig, out)``: ``out[0]`` the level of the certified set (≤ 1 inside), ``out[1]``
  the largest constraint b_i x (≤ 1 inside), ``out[2:]`` the model's further checks (≤ 1 when they hold);
- ``input(mon, u, sig) -> float``: the commanded input over its bound (≤ 1 when it holds);
- ``greedy(mon, t, x, sig, g)``: the signs in [−1, 1] of the greedy worst-case disturbance.

Disturbance kinds (``kind`` per run, the order of ``scenarios.DIST_KINDS``): 0 constant +, 1 constant −,
2 bang-bang (the sign flips at the drawn switching instants), 3 greedy (the monitor's signs, 0 → +1),
4 sinusoid (sin(ωt + φ)); w = offset + bound ⊙ s with s the kind's signal.
"""

from __future__ import annotations

import functools
import math
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numba
import numpy as np

from ccbook.loops.compiled import BLOW_UP, Horizon, Sizes, work
from ccbook.sim.kernels import dispatch, jump, kernel_stamp, quiet_compile, reset, rhs, step, twin

__all__ = ["Attack", "Loop", "Outcome", "Record", "attack", "checks", "input_ratio", "greedy"]


def checks(mon, t, x, sig, out):
    """The monitor's state checks into ``out`` (level, constraint, further checks)."""
    type(mon).checks(mon, t, x, sig, out)


def input_ratio(mon, u, sig):
    """The monitor's input check: the commanded input over its bound."""
    return type(mon).input(mon, u, sig)


def greedy(mon, t, x, sig, g):
    """The monitor's signs of the greedy worst-case disturbance into ``g``."""
    type(mon).greedy(mon, t, x, sig, g)


dispatch(checks, "monitor", "checks")
dispatch(input_ratio, "monitor", "input")
dispatch(greedy, "monitor", "greedy")


class Attack(NamedTuple):
    """The per-run scenario arrays of :func:`attack` (``runs`` rows; n states; q disturbances; S switches).

    ``x0`` (runs, n) the starts; ``plant`` (runs,) indexes the tuple of plants; ``kind`` (runs,) the
    disturbance kind; ``sign0`` (runs, q) the first sign; ``switch`` (runs, q, S) the bang-bang switching
    instants; ``omega``, ``phase`` (runs, q) the sinusoids; ``bound``, ``offset`` (q,) give
    w = offset + bound ⊙ s.
    """

    x0: np.ndarray
    plant: np.ndarray
    kind: np.ndarray
    sign0: np.ndarray
    switch: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    bound: np.ndarray
    offset: np.ndarray


class Loop(NamedTuple):
    """The kernels of the attacked loop: the plants (one per parameter extreme), the law, the monitor."""

    plants: tuple
    law: NamedTuple
    monitor: NamedTuple


class Outcome(NamedTuple):
    """What each run reached (arrays of shape (runs,); ``extra`` (runs, e) for the further checks).

    The largest level and its instant ``peak``, the largest constraint and input ratio, the smallest
    interval between two sends (inf without two), whether the run diverged.
    """

    level: np.ndarray
    peak: np.ndarray
    constraint: np.ndarray
    input: np.ndarray
    extra: np.ndarray
    gap: np.ndarray
    diverged: np.ndarray


class Record(NamedTuple):
    """The running maxima the loop writes, row r per run.

    ``level``, ``peak`` (runs,); ``top`` (runs, 2 + e): the input ratio, the constraint, the further
    checks; ``gap`` (runs,) the smallest interval between sends; ``diverged`` (runs,).
    """

    level: np.ndarray
    peak: np.ndarray
    top: np.ndarray
    gap: np.ndarray
    diverged: np.ndarray


@twin
def _start(loop, sc, r, wk, rec):
    """Row r's start: x(0), the law's reset, the disturbance's first sign and switch, the first checks."""
    for i in range(wk.x.shape[0]):
        wk.x[i] = sc.x0[r, i]
    for i in range(wk.state.shape[0]):
        wk.state[i] = 0.0
    reset(loop.law, wk.state)
    for i in range(wk.u.shape[0]):
        wk.u[i] = 0.0
    for i in range(wk.sig.shape[0]):
        wk.sig[i] = 0.0
    for i in range(wk.obs.shape[0]):
        wk.obs[i] = 0.0
    for j in range(wk.w.shape[0]):
        wk.w[j], wk.g[j], wk.ptr[j] = 0.0, 0.0, 0.0
        wk.sign[j] = sc.sign0[r, j]
        wk.nxt[j] = sc.switch[r, j, 0] if sc.kind[r] == 2 else np.inf
    checks(loop.monitor, 0.0, wk.x, wk.sig, wk.obs)
    rec.level[r], rec.peak[r] = wk.obs[0], 0.0
    rec.top[r, 0] = 0.0
    for i in range(1, rec.top.shape[1]):
        rec.top[r, i] = wk.obs[i]


@twin
def _observe(mon, t, wk, rec, r):
    """The monitor's checks at t, folded into row r's maxima."""
    checks(mon, t, wk.x, wk.sig, wk.obs)
    if wk.obs[0] > rec.level[r]:
        rec.level[r], rec.peak[r] = wk.obs[0], t
    for i in range(1, rec.top.shape[1]):
        rec.top[r, i] = max(rec.top[r, i], wk.obs[i])


@twin
def _disturbance(sc, mon, r, t, wk):
    """W at t for run r (module notes): one bang-bang flip per call, as the switching instants pass."""
    q, kind, w = wk.w.shape[0], sc.kind[r], wk.w
    if kind == 2:
        last = sc.switch.shape[2]
        for j in range(q):
            if t >= wk.nxt[j]:
                wk.sign[j] = -wk.sign[j]
                wk.ptr[j] += 1.0
                nxt = int(wk.ptr[j])
                wk.nxt[j] = np.inf if nxt >= last else sc.switch[r, j, nxt]
    if kind == 3:
        greedy(mon, t, wk.x, wk.sig, wk.g)
        for j in range(q):
            w[j] = sc.offset[j] + sc.bound[j] * (1.0 if wk.g[j] == 0.0 else wk.g[j])
    elif kind == 4:
        for j in range(q):
            w[j] = sc.offset[j] + sc.bound[j] * math.sin(sc.omega[r, j] * t + sc.phase[r, j])
    else:
        for j in range(q):
            w[j] = sc.offset[j] + sc.bound[j] * wk.sign[j]


@twin
def _rk4(plant, s, h, wk):
    """y: one classical RK4 sub-step of length h from x, u and w held."""
    x, y, u, w, k1, k2, k3, k4 = wk.x, wk.y, wk.u, wk.w, wk.k1, wk.k2, wk.k3, wk.k4
    rhs(plant, s, x, u, w, k1)
    for i in range(x.shape[0]):
        y[i] = x[i] + 0.5 * h * k1[i]
    rhs(plant, s + 0.5 * h, y, u, w, k2)
    for i in range(x.shape[0]):
        y[i] = x[i] + 0.5 * h * k2[i]
    rhs(plant, s + 0.5 * h, y, u, w, k3)
    for i in range(x.shape[0]):
        y[i] = x[i] + h * k3[i]
    rhs(plant, s + h, y, u, w, k4)
    for i in range(x.shape[0]):
        y[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@twin
def _substep(plant, s, h, rk4, wk):
    """Advance x by one sub-step of length h (Euler or RK4); False, x kept, when it would blow up."""
    x, y = wk.x, wk.y
    if rk4:
        _rk4(plant, s, h, wk)
    else:
        rhs(plant, s, x, wk.u, wk.w, wk.k1)
        for i in range(x.shape[0]):
            y[i] = x[i] + h * wk.k1[i]
    for i in range(x.shape[0]):
        if not abs(y[i]) < BLOW_UP:
            return False
    for i in range(x.shape[0]):
        x[i] = y[i]
    return True


@twin
def _run(loop, sc, r, horizon, wk, rec):
    """One run r of the batch (module notes); writes row r of ``rec``; whether it diverged."""
    _start(loop, sc, r, wk, rec)
    plant, law, mon = loop.plants[sc.plant[r]], loop.law, loop.monitor
    last = -np.inf
    dt, substeps = horizon.dt, horizon.substeps
    h = dt / substeps
    for k in range(horizon.steps):
        t = k * dt
        if jump(law, wk.state, t, wk.x):
            _observe(mon, t, wk, rec, r)
        if step(law, wk.state, t, wk.x, wk.u, wk.sig):
            rec.gap[r] = min(rec.gap[r], t - last)
            last = t
        rec.top[r, 0] = max(rec.top[r, 0], input_ratio(mon, wk.u, wk.sig))
        for j in range(substeps):
            s = t + j * h
            _disturbance(sc, mon, r, s, wk)
            if not _substep(plant, s, h, horizon.rk4, wk):
                return True
            _observe(mon, s + h, wk, rec, r)
    return False


@functools.cache
def _loops():
    stamp = kernel_stamp()

    def batch(loop, sc, horizon, wk, rec, rows):
        stamp  # noqa: B018 (the kernels' fingerprint: part of numba's cache key)
        for r in range(rows[0], rows[1]):
            rec.diverged[r] = _run(loop, sc, r, horizon, wk, rec)

    return numba.njit(cache=True, nogil=True)(batch)


def _workers(runs: int) -> int:
    """Threads for ``runs`` runs: one per core numba may use, none idle (the loop releases the GIL)."""
    return max(1, min(runs, numba.config.NUMBA_NUM_THREADS))


def attack(loop: Loop, sc: Attack, horizon: Horizon, sizes: Sizes, compiled: bool = True) -> Outcome:
    """Run every row of the scenario table ``sc`` for ``horizon`` (module notes).

    Parameters
    ----------
    loop : Loop
        The plant kernels (of one type; run r uses ``plants[sc.plant[r]]``), the law kernel (built for
        the step ``horizon.dt``) and the monitor kernel.
    sc : Attack
        The runs: starts ``x0`` (runs, n) and disturbances.
    horizon : Horizon
        ``steps`` law steps of ``dt``, each integrated by ``substeps`` sub-steps, by RK4 if ``rk4``.
    sizes : Sizes
        p inputs, q disturbances, m law signals, the law's state size, e further checks.
    compiled : bool
        False runs the same loop in plain Python (a plant, law or monitor of the reader's own).

    Returns
    -------
    Outcome
    """
    runs, n = sc.x0.shape
    top = np.empty((runs, 2 + sizes.e))
    rec = Record(np.empty(runs), np.empty(runs), top, np.full(runs, np.inf), np.zeros(runs, np.bool_))
    sc = sc._replace(x0=np.ascontiguousarray(sc.x0, dtype=np.float64))
    horizon = Horizon(int(horizon.steps), float(horizon.dt), int(horizon.substeps), bool(horizon.rk4))
    loop = Loop(tuple(loop.plants), loop.law, loop.monitor)
    if compiled:
        with quiet_compile():
            batch = _loops()
            batch(loop, sc, horizon, work(n, sizes), rec, (0, min(runs, 1)))  # compiles before the threads
        edges = np.linspace(min(runs, 1), runs, _workers(runs) + 1).astype(int)
        with ThreadPoolExecutor(len(edges) - 1) as pool:
            jobs = [
                pool.submit(batch, loop, sc, horizon, work(n, sizes), rec, (int(a), int(b)))
                for a, b in zip(edges[:-1], edges[1:])
            ]
            for job in jobs:
                job.result()
    else:
        wk = work(n, sizes)
        for r in range(runs):
            rec.diverged[r] = _run(loop, sc, r, horizon, wk, rec)
    return Outcome(rec.level, rec.peak, rec.top[:, 1], rec.top[:, 0], rec.top[:, 2:], rec.gap, rec.diverged)
