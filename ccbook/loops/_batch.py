"""Many closed-loop runs at once, compiled: the falsification harness's integrator.

Every run steps the same kernels as a single simulation (:mod:`ccbook.loops._compiled`): the case's
plant (one of a few, one per extreme of the uncertain parameters), its law, and an adversarial
disturbance drawn per run (:mod:`ccbook.studies.falsification._scenarios` draws them), while a
**monitor** kernel reads off the theorem's conclusions. The runs are independent and numba spreads
them over the cores (one thread per core, each a share of the runs; the compiled loop releases the
GIL).

The scheme (:func:`attack`), per run: at t_k = t0 + k dt (t0 the run's start: 0 but for an aimed start)
the law may restart part of the state (``jump``) and then sends u_k, held over the step; the plant is
integrated over [t_k, t_k + dt] by ``substeps`` sub-steps of length h, each with w evaluated at its start
and held over it, by explicit Euler
(``substeps = 1``: the case's own engine) or by classical RK4 (the reference, ten sub-steps of dt/10).
After every sub-step (and every restart) the monitor's ``checks`` are taken; after every law call its
``input``; sends closer than h_min are measured. A run whose state leaves |x_i| < 1e8 (or becomes NaN)
stops there and is marked diverged.

The monitor protocol (a NamedTuple class, as the kernels of :mod:`ccbook.sim._kernels`):

- ``checks(mon, t, x, sig, out)``: ``out[0]`` the level of the certified set (≤ 1 inside), ``out[1]``
  the largest constraint b_i x (≤ 1 inside), ``out[2:]`` the model's further checks (≤ 1 when they hold);
- ``input(mon, u, sig) -> float``: the commanded input over its bound (≤ 1 when it holds);
- ``greedy(mon, t, x, sig, g)``: the signs in [−1, 1] of the greedy worst-case disturbance.

The loop's numbers come in records (:class:`Loop`, :class:`Attack`, the ``Horizon`` and ``Sizes`` of
:mod:`ccbook.loops._compiled`, :class:`Record`); a run reads each once, steps its own local arrays and
keeps its running maxima locally, written to its row of the record when it ends. What it does at every
sub-step is written so that numba keeps no reference counts there: a compiled function that calls
another function keeps a count of every array it takes (two atomic operations per array and call, since
the call may raise), one that calls nothing keeps none. So the sub-step calls only such leaves (the
plant's ``rhs``, the monitor's ``checks`` with its helpers inlined, :func:`_keep`, the disturbance's
helpers), never a helper that takes the records or calls a kernel in turn, and the piecewise-constant
disturbances are recomputed only when a switching instant passes (the values are the same as if
recomputed at every sub-step); a monitor holds its numbers in tuples of floats
(:class:`~ccbook.loops._monitors.EllipsoidMonitor`). The pendulum's cost per step and core fell from 0.33
to about 0.09 µs (CPU time, loaded machine), with the same results bit for bit.

Disturbance kinds (``kind`` per run, the order of ``scenarios.DIST_KINDS``): 0 constant +, 1 constant −,
2 bang-bang (the sign flips at the drawn switching instants), 3 greedy (the monitor's signs, 0 → +1),
4 sinusoid (sin(ωt + φ)), 5 corner (constant, the signs ``sign0``); w = offset + bound ⊙ s with s the
kind's signal.
"""

from __future__ import annotations

import functools
import math
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numba
import numpy as np

from ccbook.loops._compiled import BLOW_UP, Horizon, Sizes
from ccbook.sim._kernels import dispatch, jump, kernel_stamp, quiet_compile, reset, rhs, step, twin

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
    w = offset + bound ⊙ s; ``t0`` (runs,) the instant each run starts at (its steps t0 + k dt).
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
    t0: np.ndarray


class Loop(NamedTuple):
    """The kernels of the attacked loop: the plants (one per parameter extreme), the law, the monitor."""

    plants: tuple
    law: NamedTuple
    monitor: NamedTuple


class Outcome(NamedTuple):
    """What each run reached (arrays of shape (runs,); ``extra`` (runs, e) for the further checks).

    The largest level and its instant ``peak`` (the time since the run's start), the largest constraint
    and input ratio, the smallest interval between two sends (inf without two), whether the run diverged.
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


@twin(inline=True)
def _run(loop, sc, r, horizon, sizes, rec):  # noqa: C901, PLR0912, PLR0915 (one compiled body: module notes)
    """One run r of the batch (module notes); writes row r of ``rec``; whether it diverged."""
    plants, law, mon = loop.plants, loop.law, loop.monitor
    steps, dt, substeps, rk4 = horizon.steps, horizon.dt, horizon.substeps, horizon.rk4
    n, p, q, m, size, e = sc.x0.shape[1], sizes.p, sizes.q, sizes.m, sizes.state, sizes.e
    plant = plants[sc.plant[r]]
    x = sc.x0[r].copy()
    state = np.zeros(size)
    reset(law, state)
    u, w, sig, g = np.zeros(p), np.zeros(q), np.zeros(m), np.zeros(q)
    obs, best = np.zeros(2 + e), np.zeros(4 + e)
    k1, k2, k3, k4, y = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    kind, t0 = sc.kind[r], sc.t0[r]
    sign, switch, omega, phase = sc.sign0[r].copy(), sc.switch[r], sc.omega[r], sc.phase[r]
    bound, offset = sc.bound, sc.offset
    nxt = np.full(q, np.inf)
    ptr = np.zeros(q, np.int64)
    if kind == 2:
        for j in range(q):
            nxt[j] = switch[j, 0]
    flip = _soonest(nxt)
    _held(sign, bound, offset, w)
    checks(mon, t0, x, sig, obs)
    best[0] = obs[0]
    for i in range(1, 2 + e):
        best[2 + i] = obs[i]
    gap, last, h, diverged = np.inf, -np.inf, dt / substeps, False
    for k in range(steps):
        t = t0 + k * dt
        if jump(law, state, t, x):
            checks(mon, t, x, sig, obs)
            _keep(obs, t - t0, best)
        if step(law, state, t, x, u, sig):
            gap = min(gap, t - last)
            last = t
        best[2] = max(best[2], input_ratio(mon, u, sig))
        for j in range(substeps):
            s = t + j * h
            if kind == 3:
                greedy(mon, s, x, sig, g)
                _greedy_w(g, bound, offset, w)
            elif kind == 4:
                _sinusoid(s, omega, phase, bound, offset, w)
            elif s >= flip:
                flip = _flip(switch, s, sign, nxt, ptr)
                _held(sign, bound, offset, w)
            rhs(plant, s, x, u, w, k1)
            if rk4:
                for i in range(n):
                    y[i] = x[i] + 0.5 * h * k1[i]
                rhs(plant, s + 0.5 * h, y, u, w, k2)
                for i in range(n):
                    y[i] = x[i] + 0.5 * h * k2[i]
                rhs(plant, s + 0.5 * h, y, u, w, k3)
                for i in range(n):
                    y[i] = x[i] + h * k3[i]
                rhs(plant, s + h, y, u, w, k4)
                for i in range(n):
                    y[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            else:
                for i in range(n):
                    y[i] = x[i] + h * k1[i]
            for i in range(n):
                diverged = diverged or not abs(y[i]) < BLOW_UP
            if diverged:
                break
            for i in range(n):
                x[i] = y[i]
            checks(mon, s + h, x, sig, obs)
            _keep(obs, s + h - t0, best)
        if diverged:
            break
    rec.level[r], rec.peak[r], rec.gap[r] = best[0], best[1], gap
    for i in range(2 + e):
        rec.top[r, i] = best[2 + i]
    return diverged


# The helpers below call nothing: numba keeps no reference counts of a function that calls nothing
# (one that calls another keeps an atomic count of each array it takes, at every call: module notes).


@twin
def _keep(obs, t, best):
    """The running maxima ``best`` (level, its instant, input ratio, obs[1:]) after the checks obs at t."""
    if obs[0] > best[0]:
        best[0], best[1] = obs[0], t
    for i in range(1, obs.shape[0]):
        best[2 + i] = max(best[2 + i], obs[i])


@twin
def _soonest(nxt):
    """The earliest of the switching instants ``nxt`` (∞ without one)."""
    soonest = np.inf
    for j in range(nxt.shape[0]):
        soonest = min(soonest, nxt[j])
    return soonest


@twin
def _flip(switch, t, sign, nxt, ptr):
    """The bang-bang signs at t: one flip per channel whose switching instant has passed; the next instant."""
    last = switch.shape[1]
    for j in range(sign.shape[0]):
        if t >= nxt[j]:
            sign[j] = -sign[j]
            ptr[j] += 1
            nxt[j] = np.inf if ptr[j] >= last else switch[j, min(ptr[j], last - 1)]
    return _soonest(nxt)


@twin
def _held(sign, bound, offset, w):
    """W = offset + bound ⊙ sign (the constant, corner and bang-bang kinds)."""
    for j in range(w.shape[0]):
        w[j] = offset[j] + bound[j] * sign[j]


@twin
def _greedy_w(g, bound, offset, w):
    """W = offset + bound ⊙ g with the greedy signs g (0 taken as +1)."""
    for j in range(w.shape[0]):
        w[j] = offset[j] + bound[j] * (1.0 if g[j] == 0.0 else g[j])


@twin
def _sinusoid(t, omega, phase, bound, offset, w):  # noqa: PLR0913, PLR0917 (hot path)
    """W = offset + bound ⊙ sin(ωt + φ)."""
    for j in range(w.shape[0]):
        w[j] = offset[j] + bound[j] * math.sin(omega[j] * t + phase[j])


@functools.cache
def _loops():
    stamp = kernel_stamp()

    def batch(loop, sc, horizon, sizes, rec, rows):
        stamp  # noqa: B018 (the kernels' fingerprint: part of numba's cache key)
        for r in range(rows[0], rows[1]):
            rec.diverged[r] = _run(loop, sc, r, horizon, sizes, rec)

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
    runs = sc.x0.shape[0]
    top = np.empty((runs, 2 + sizes.e))
    rec = Record(np.empty(runs), np.empty(runs), top, np.full(runs, np.inf), np.zeros(runs, np.bool_))
    sc = sc._replace(x0=np.ascontiguousarray(sc.x0, dtype=np.float64))
    horizon = Horizon(int(horizon.steps), float(horizon.dt), int(horizon.substeps), bool(horizon.rk4))
    loop = Loop(tuple(loop.plants), loop.law, loop.monitor)
    if compiled:
        with quiet_compile():
            batch = _loops()
            batch(loop, sc, horizon, sizes, rec, (0, min(runs, 1)))  # compiles before the threads
        edges = np.linspace(min(runs, 1), runs, _workers(runs) + 1).astype(int)
        with ThreadPoolExecutor(len(edges) - 1) as pool:
            jobs = [
                pool.submit(batch, loop, sc, horizon, sizes, rec, (int(a), int(b)))
                for a, b in zip(edges[:-1], edges[1:])
            ]
            for job in jobs:
                job.result()
    else:
        for r in range(runs):
            rec.diverged[r] = _run(loop, sc, r, horizon, sizes, rec)
    return Outcome(rec.level, rec.peak, rec.top[:, 1], rec.top[:, 0], rec.top[:, 2:], rec.gap, rec.diverged)
