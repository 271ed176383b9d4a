"""The compiled closed loop: explicit Euler (the thesis's method) or RK4, for any plant, law and w.

One loop (:func:`closed_loop`) steps every kernel of :mod:`ccbook.sim._kernels` the way
:func:`ccbook.sim._engine.simulate` steps the engine's objects, in the same order of operations: at
t_k = k dt the law may first restart part of the state (``jump``), then sends u_k (held over the step),
w_k = w(t_k, x_k) is evaluated, and x_{k+1} = x_k + dt f(t_k, x_k, u_k, w_k) (RK4: the engine's stages,
w re-evaluated at the midpoint and the end). The run stops, as the engine's does, at the first check
(every 64 steps) that finds some |x_i| ≥ 1e8 or NaN.

The loop's numbers travel in small records: :class:`Horizon` (how long, how finely), :class:`Sizes`
and :class:`Trace` (what it records). Inside, the compiled body reads each record once and passes
its arrays one by one: a field of a record read inside a compiled call costs an atomic reference
count, and a helper that read its arrays from a record at every step made the loop 1.5 to 2.5 times
slower (measured with ``python -m ccbook bench``), so the step is one body and its helpers take arrays.

numba compiles the loop once per combination of kernel types (the first run of a case, a few
seconds) and caches it on disk under :func:`ccbook.sim._kernels.kernel_stamp`, so a kernel edited
anywhere is compiled again on its next run and nothing else is needed. The loop is compiled with the
flags of the batch loop (:mod:`ccbook.loops._batch`, ``nogil``, whose run body is inlined into it):
numba keys each kernel it compiles on the caller's flags too, so with the same flags the kernels both
loops call are compiled once for both.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numba
import numpy as np

from ccbook.sim._kernels import jump, kernel_stamp, quiet_compile, reset, rhs, step, twin, value

__all__ = ["closed_loop", "BLOW_UP", "Horizon", "Sizes", "Trace"]

#: The divergence level of the engine (:mod:`ccbook.sim._engine`).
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


class Trace(NamedTuple):
    """What a run records: X (steps+1, n), U (steps+1, p), W (steps+1, q), S (steps+1, m), sent (steps,)."""

    X: np.ndarray
    U: np.ndarray
    W: np.ndarray
    S: np.ndarray
    sent: np.ndarray


@twin
def _rk4(plant, dist, t, x, u, w, dt, k1, k2, k3, k4, y, w2):  # noqa: PLR0913, PLR0917 (hot path)
    """One RK4 step from x with u held, as the engine's (w re-evaluated at the midpoint and the end)."""
    n = x.shape[0]
    half, sixth = 0.5 * dt, dt / 6.0
    rhs(plant, t, x, u, w, k1)
    for i in range(n):
        y[i] = x[i] + half * k1[i]
    value(dist, t + half, y, w2)
    rhs(plant, t + half, y, u, w2, k2)
    for i in range(n):
        y[i] = x[i] + half * k2[i]
    rhs(plant, t + half, y, u, w2, k3)
    for i in range(n):
        y[i] = x[i] + dt * k3[i]
    value(dist, t + dt, y, w2)
    rhs(plant, t + dt, y, u, w2, k4)
    for i in range(n):
        x[i] = x[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@functools.cache
def _loop():  # noqa: C901 (the compiled body inside: module notes)
    stamp = kernel_stamp()

    def loop(plant, law, dist, horizon, trace, state):  # noqa: C901 (one compiled body: module notes)
        stamp  # noqa: B018 (the kernels' fingerprint: part of numba's cache key, see the module notes)
        steps, dt, rk4 = horizon.steps, horizon.dt, horizon.rk4
        X, U, W, S, sent = trace
        x0 = X[0]
        n = x0.shape[0]
        x = np.empty(n)
        for i in range(n):
            x[i] = x0[i]
            X[0, i] = x0[i]
        reset(law, state)
        u, w, sig = np.zeros(U.shape[1]), np.zeros(W.shape[1]), np.zeros(S.shape[1])
        k1, k2, k3, k4, y, w2 = (
            np.empty(n),
            np.empty(n),
            np.empty(n),
            np.empty(n),
            np.empty(n),
            np.empty(w.size),
        )
        for k in range(steps):
            t = k * dt
            jump(law, state, t, x)
            sent[k] = step(law, state, t, x, u, sig)
            value(dist, t, x, w)
            if rk4:
                _rk4(plant, dist, t, x, u, w, dt, k1, k2, k3, k4, y, w2)
            else:
                rhs(plant, t, x, u, w, k1)
                for i in range(n):
                    x[i] = x[i] + dt * k1[i]
            for i in range(u.shape[0]):
                U[k, i] = u[i]
            for i in range(w.shape[0]):
                W[k, i] = w[i]
            for i in range(sig.shape[0]):
                S[k, i] = sig[i]
            for i in range(n):
                X[k + 1, i] = x[i]
            if k % 64 == 0:
                for i in range(n):
                    if not abs(x[i]) < BLOW_UP:
                        return k + 2, True
        return steps + 1, False

    return numba.njit(cache=True, nogil=True)(loop)  # the batch's flags: the kernels are shared


def closed_loop(plant, law, dist, x0, horizon: Horizon, sizes: Sizes):
    """Run the compiled loop; returns the arrays it filled.

    Parameters
    ----------
    plant, law, dist : NamedTuple
        The kernels (:mod:`ccbook.sim._kernels`).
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
    clock = Horizon(steps, float(horizon.dt), 1, bool(horizon.rk4))
    with quiet_compile():
        count, diverged = _loop()(plant, law, dist, clock, trace, np.zeros(sizes.state))
    return count, bool(diverged), trace
