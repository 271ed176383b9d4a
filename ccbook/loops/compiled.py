"""The compiled closed loop: explicit Euler (the thesis's method) or RK4, for any plant, law and w.

One loop (:func:`closed_loop`) steps every kernel of :mod:`ccbook.sim.kernels` the way
:func:`ccbook.sim.engine.simulate` steps the engine's objects, in the same order of operations: at
t_k = k dt the law may first restart part of the state (``jump``), then sends u_k (held over the step),
w_k = w(t_k, x_k) is evaluated, and x_{k+1} = x_k + dt f(t_k, x_k, u_k, w_k) (RK4: the engine's stages,
w re-evaluated at the midpoint and the end). The run stops, as the engine's does, at the first check
(every 64 steps) that finds some |x_i| ≥ 1e8 or NaN.

numba compiles the loop once per combination of kernel types (the first run of a case, a few
seconds) and caches it on disk under :func:`ccbook.sim.kernels.kernel_stamp`, so a kernel edited
anywhere is compiled again on its next run and nothing else is needed.
"""

from __future__ import annotations

import functools

import numba
import numpy as np

from ccbook.sim.kernels import jump, kernel_stamp, quiet_compile, reset, rhs, step, twin, value

__all__ = ["closed_loop", "BLOW_UP"]

#: The divergence level of the engine (:mod:`ccbook.sim.engine`).
BLOW_UP = 1e8


@twin
def _rk4(plant, dist, t, x, u, w, dt, k1, k2, k3, k4, y, w2):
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
def _loop(rk4: bool):
    stamp = kernel_stamp()

    def loop(plant, law, dist, x0, steps, dt, X, U, W, S, sent, state):
        stamp  # noqa: B018 (the kernels' fingerprint: part of numba's cache key, see the module notes)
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

    return numba.njit(cache=True)(loop)


def closed_loop(plant, law, dist, x0, steps: int, dt: float, *, rk4: bool, sizes, state_size: int):
    """Run the compiled loop; returns the arrays it filled.

    Parameters
    ----------
    plant, law, dist : NamedTuple
        The kernels (:mod:`ccbook.sim.kernels`).
    x0 : ndarray, shape (n,)
    steps : int
        Steps of dt (checked by the caller against :mod:`ccbook.limits`).
    dt : float
    rk4 : bool
        RK4 instead of explicit Euler.
    sizes : (int, int, int)
        p inputs, q disturbances, m signals.
    state_size : int
        Length of the law's state.

    Returns
    -------
    tuple
        (count, diverged, X (steps+1, n), U (steps+1, p), W (steps+1, q), S (steps+1, m), sent (steps,)):
        ``count`` samples were recorded; the rows after them are unset.
    """
    p, q, m = sizes
    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    X = np.empty((steps + 1, x0.size))
    U, W, S = np.empty((steps + 1, p)), np.empty((steps + 1, q)), np.empty((steps + 1, m))
    sent = np.zeros(steps, dtype=np.bool_)
    state = np.zeros(state_size)
    with quiet_compile():
        count, diverged = _loop(bool(rk4))(plant, law, dist, x0, steps, dt, X, U, W, S, sent, state)
    return count, bool(diverged), X, U, W, S, sent
