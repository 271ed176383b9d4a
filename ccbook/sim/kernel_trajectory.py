"""A :class:`~ccbook.sim.engine.Trajectory` from the arrays a compiled closed loop filled.

The compiled loops (numba) write states, inputs, disturbances, signals and update flags into
preallocated arrays of ``steps + 1`` rows; :func:`kernel_trajectory` cuts them to the recorded length
and repeats the last input, disturbance and signal row, exactly as :func:`ccbook.sim.engine.simulate`
does, so both paths return the same record. Numpy only (no numba); no copies of the long arrays.
"""

from __future__ import annotations

import numpy as np

from ccbook.sim.engine import Trajectory

__all__ = ["kernel_trajectory"]


def kernel_trajectory(  # noqa: PLR0917 (the compiled loops' call, refactored with them)
    dt, count, x, u, w, signals, names, sent=None, diverged=False
) -> Trajectory:
    """Pack a compiled run of ``count`` recorded states (the arrays are used in place).

    Parameters
    ----------
    dt : float
    count : int
        Recorded states N (steps taken + 1).
    x : ndarray, shape (≥ N, n)
    u, w : ndarray, shape (≥ N, p), (≥ N, q)
        Row k is held on [t_k, t_{k+1}); row N − 1 is overwritten with row N − 2.
    signals : ndarray, shape (≥ N, m)
        Column j is the signal ``names[j]``; row N − 1 is overwritten as u.
    names : sequence of str, length m
    sent : ndarray of bool, shape (≥ N − 1,), optional
        Whether the law sent a new value at step k; None: at every step (the engine's rule for a
        law without ``updated``).
    diverged : bool

    Returns
    -------
    Trajectory
    """
    t = dt * np.arange(count)
    steps = count - 1
    if steps == 0:
        empty = np.empty((1, 0))
        return Trajectory(t, x[:1], empty, empty, t[:0].copy(), {}, bool(diverged))
    for a in (u, w, signals):
        a[steps] = a[steps - 1]
    updates = t[:-1].copy() if sent is None else t[:steps][sent[:steps]]
    named = {name: signals[:count, j] for j, name in enumerate(names)}
    return Trajectory(t, x[:count], u[:count], w[:count], updates, named, bool(diverged))
