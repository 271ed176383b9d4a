"""The compiled closed loop: explicit Euler (the thesis's method) or RK4, for any plant, law and w.

One loop (:func:`closed_loop`) steps every kernel of :mod:`ccbook.sim.kernels` the way
:func:`ccbook.sim.engine.simulate` steps the engine's objects, in the same order of operations: at
t_k = k dt the law may first restart part of the state (``jump``), then sends u_k (held over the step),
w_k = w(t_k, x_k) is evaluated, and x_{k+1} = x_k + dt f(t_k, x_k, u_k, w_k) (RK4: the engine's stages,
w re-evaluated at the midpoint and the end). The run stops, as the engine's does, at the first check
(every 64 steps) that finds some |x_i| ≥ 1e8 or NaN.

The loop's numbers travel in three small records: :class:`Horizon` (how long, how finely),
:class:`Work` (the vectors one run steps in place) and :class:`Trace` (what it records).

numba compiles the loop once per combination of kernel types (the first run of a case, a few
seconds) and caches it on disk under :func:`ccbook.sim.kernels.kernel_stamp`, so a kernel edited
anywhere is compiled again on its next run and nothing else is needed.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numba
import numpy as np

from ccbook.sim.kernels import jump, kernel_stamp, quiet_compile, reset, rhs, step, twin, value

__all__ = ["closed_loop", "BLOW_UP", "Horizon", "Sizes", "Work", "Trace", "work"]

#: The divergence level of the engine (:mod:`ccbook.sim.engine`).
BLOW_UP = 1e8


class Horizon(NamedTuple):
    """``steps`` steps of ``dt``, each integrated by ``substeps`` sub-steps, by RK4 if ``rk4``."""

    steps: int
    dt: float
    substeps: int = 1
    rk4: bool = False


class Sizes(NamedTuple):
    """p inputs, q disturbances, m law signals, the law's state size, e further checks of a monitor."""

    p: int
    q: int
    m: int
    state: int
    e: int = 0


class Work(NamedTuple):
    """The vectors one run steps in place (all float, shape (n,), (p,), (q,), ... as named).

    ``x`` the state, ``u`` the input sent, ``w`` the disturbance, ``sig`` the law's signals, ``state``
    the law's own state, ``k1``–``k4``, ``y``, ``w2`` the integrator's stages; for a batch run
    (:mod:`ccbook.loops.batch`) also ``obs`` the monitor's checks (2 + e,), and the disturbance's
    ``sign``, next switching instant ``nxt``, switch count ``ptr`` and greedy signs ``g`` (q,).
    """

    x: np.ndarray
    u: np.ndarray
    w: np.ndarray
    sig: np.ndarray
    state: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    k3: np.ndarray
    k4: np.ndarray
    y: np.ndarray
    w2: np.ndarray
    obs: np.ndarray
    sign: np.ndarray
    nxt: np.ndarray
    ptr: np.ndarray
    g: np.ndarray


def work(n: int, sizes: Sizes) -> Work:
    """Fresh :class:`Work` for a state of size n."""
    p, q, m, s, e = sizes
    return Work(*(np.zeros(size) for size in (n, p, q, m, s, n, n, n, n, n, q, 2 + e, q, q, q, q)))


class Trace(NamedTuple):
    """What a run records: X (steps+1, n), U (steps+1, p), W (steps+1, q), S (steps+1, m), sent (steps,)."""

    X: np.ndarray
    U: np.ndarray
    W: np.ndarray
    S: np.ndarray
    sent: np.ndarray


@twin
def _rk4(plant, dist, t, dt, wk):
    """One RK4 step from x with u held, as the engine's (w re-evaluated at the midpoint and the end)."""
    x, y, k1, k2, k3, k4, w2 = wk.x, wk.y, wk.k1, wk.k2, wk.k3, wk.k4, wk.w2
    half, sixth = 0.5 * dt, dt / 6.0
    rhs(plant, t, x, wk.u, wk.w, k1)
    for i in range(x.shape[0]):
        y[i] = x[i] + half * k1[i]
    value(dist, t + half, y, w2)
    rhs(plant, t + half, y, wk.u, w2, k2)
    for i in range(x.shape[0]):
        y[i] = x[i] + half * k2[i]
    rhs(plant, t + half, y, wk.u, w2, k3)
    for i in range(x.shape[0]):
        y[i] = x[i] + dt * k3[i]
    value(dist, t + dt, y, w2)
    rhs(plant, t + dt, y, wk.u, w2, k4)
    for i in range(x.shape[0]):
        x[i] = x[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@twin
def _euler(plant, t, dt, wk):
    """One explicit Euler step from x with u and w held."""
    rhs(plant, t, wk.x, wk.u, wk.w, wk.k1)
    for i in range(wk.x.shape[0]):
        wk.x[i] = wk.x[i] + dt * wk.k1[i]


@twin
def _store(trace, k, wk):
    """Row k of U, W, S and row k + 1 of X."""
    for i in range(wk.u.shape[0]):
        trace.U[k, i] = wk.u[i]
    for i in range(wk.w.shape[0]):
        trace.W[k, i] = wk.w[i]
    for i in range(wk.sig.shape[0]):
        trace.S[k, i] = wk.sig[i]
    for i in range(wk.x.shape[0]):
        trace.X[k + 1, i] = wk.x[i]


@twin
def _blown(x):
    """Whether some |x_i| ≥ 1e8 or is NaN."""
    for i in range(x.shape[0]):
        if not abs(x[i]) < BLOW_UP:
            return True
    return False


@functools.cache
def _loop():
    stamp = kernel_stamp()

    def loop(plant, law, dist, horizon, wk, trace):
        stamp  # noqa: B018 (the kernels' fingerprint: part of numba's cache key, see the module notes)
        reset(law, wk.state)
        dt = horizon.dt
        for k in range(horizon.steps):
            t = k * dt
            jump(law, wk.state, t, wk.x)
            trace.sent[k] = step(law, wk.state, t, wk.x, wk.u, wk.sig)
            value(dist, t, wk.x, wk.w)
            if horizon.rk4:
                _rk4(plant, dist, t, dt, wk)
            else:
                _euler(plant, t, dt, wk)
            _store(trace, k, wk)
            if k % 64 == 0 and _blown(wk.x):
                return k + 2, True
        return horizon.steps + 1, False

    return numba.njit(cache=True)(loop)


def closed_loop(plant, law, dist, x0, horizon: Horizon, sizes: Sizes):
    """Run the compiled loop; returns the arrays it filled.

    Parameters
    ----------
    plant, law, dist : NamedTuple
        The kernels (:mod:`ccbook.sim.kernels`).
    x0 : ndarray, shape (n,)
    horizon : Horizon
        Steps of dt (checked by the caller against :mod:`ccbook.limits`); ``rk4`` for RK4 instead of
        explicit Euler (``substeps`` is not used: one step is one engine step).
    sizes : Sizes
        p inputs, q disturbances, m signals, the law's state size.

    Returns
    -------
    count : int
        Samples recorded; the rows of ``trace`` after them are unset.
    diverged : bool
    trace : Trace
        X (steps+1, n), U (steps+1, p), W (steps+1, q), S (steps+1, m), sent (steps,).
    """
    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    steps, n = int(horizon.steps), x0.size
    columns = (n, sizes.p, sizes.q, sizes.m)
    trace = Trace(*(np.empty((steps + 1, c)) for c in columns), np.zeros(steps, dtype=np.bool_))
    trace.X[0] = x0
    wk = work(n, sizes)
    wk.x[:] = x0
    clock = Horizon(steps, float(horizon.dt), 1, bool(horizon.rk4))
    with quiet_compile():
        count, diverged = _loop()(plant, law, dist, clock, wk, trace)
    return count, bool(diverged), trace
