"""A :class:`~ccbook.sim._engine.Trajectory` from the arrays a compiled closed loop filled.

The compiled loops (numba) write states, inputs, disturbances, signals and update flags into
preallocated arrays of ``steps + 1`` rows; :func:`kernel_trajectory` cuts them to the recorded length
and repeats the last input, disturbance and signal row, exactly as :func:`ccbook.sim._engine.simulate`
does, so both paths return the same record; no copies of the long arrays.
"""

from __future__ import annotations

import numpy as np

from ccbook.loops._compiled import Trace
from ccbook.sim._engine import Trajectory

__all__ = ["kernel_trajectory"]


def kernel_trajectory(trace: Trace, dt: float, count: int, names, diverged: bool = False) -> Trajectory:
    """Pack a compiled run of ``count`` recorded states (the arrays of ``trace`` are used in place).

    Parameters
    ----------
    trace : Trace
        ``X`` (≥ N, n); ``U``, ``W`` (≥ N, p), (≥ N, q): row k is held on [t_k, t_{k+1}), row N − 1
        is overwritten with row N − 2; ``S`` (≥ N, m): column j is the signal ``names[j]``, row N − 1
        overwritten as U; ``sent`` (≥ N − 1,) whether the law sent a new value at step k.
    dt : float
    count : int
        Recorded states N (steps taken + 1).
    names : sequence of str, length m
    diverged : bool

    Returns
    -------
    Trajectory
    """
    t = dt * np.arange(count)
    steps = count - 1
    x, u, w, signals, sent = trace
    if steps == 0:
        empty = np.empty((1, 0))
        return Trajectory(t, x[:1], empty, empty, t[:0].copy(), {}, bool(diverged))
    for a in (u, w, signals):
        a[steps] = a[steps - 1]
    updates = t[:steps][sent[:steps]]
    named = {name: signals[:count, j] for j, name in enumerate(names)}
    return Trajectory(t, x[:count], u[:count], w[:count], updates, named, bool(diverged))
