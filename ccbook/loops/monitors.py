"""Monitors of the falsification harness (:mod:`ccbook.loops.batch`): what a run must not leave.

:class:`EllipsoidMonitor` is the common case: the level xᵀRx of ℰ(R) on (part of) the plant state, the
faces b x ≤ 1, |u_j| ≤ u_max,j on the law's output, and the greedy disturbance w = sign(xᵀRD) (the sign
that raises xᵀRx fastest). A case with another certificate writes its own monitor class with the same
three functions (the OMR's product of ellipsoids, chapter 4's interval coordinates).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ccbook.sim.controllers import quadratic
from ccbook.sim.kernels import kernel

__all__ = ["EllipsoidMonitor", "ellipsoid_monitor", "largest_face"]


@kernel(inline=True)
def largest_face(b, x):
    """max_i b_i x over the faces b (k, m) on the first m entries of x (−∞ without faces)."""
    top = -np.inf
    for i in range(b.shape[0]):
        acc = 0.0
        for j in range(b.shape[1]):
            acc += b[i, j] * x[j]
        top = max(top, acc)
    return top


@kernel
def ellipsoid_checks(mon, t, x, sig, out):
    """The level xᵀRx and max_i b_i x (−∞ without faces)."""
    out[0] = quadratic(mon.R, x)
    out[1] = largest_face(mon.b, x)


@kernel
def ellipsoid_input(mon, u, sig):
    """max_j |u_j| / u_max,j (0 for a law without inputs)."""
    u_max, top = mon.u_max, 0.0
    for j in range(u.shape[0]):
        top = max(top, abs(u[j]) / u_max[j])
    return top


@kernel
def ellipsoid_greedy(mon, t, x, sig, g):
    """g_j = sign((xᵀ R D)_j): the disturbance that raises xᵀRx fastest."""
    RD = mon.RD
    for j in range(g.shape[0]):
        acc = 0.0
        for i in range(RD.shape[0]):
            acc += x[i] * RD[i, j]
        g[j] = 1.0 if acc > 0 else (-1.0 if acc < 0 else 0.0)


class EllipsoidMonitor(NamedTuple):
    """ℰ(R) (R (r, r) on the first r states), faces b (k, n), u_max (p,), RD = R D (r, q)."""

    R: np.ndarray
    b: np.ndarray
    u_max: np.ndarray
    RD: np.ndarray
    checks = ellipsoid_checks
    input = ellipsoid_input
    greedy = ellipsoid_greedy


def ellipsoid_monitor(R, b, u_max, D) -> EllipsoidMonitor:
    """The monitor of ℰ(R), b x ≤ 1 and |u| ≤ u_max for a plant whose disturbance enters through D.

    Parameters
    ----------
    R : array_like, shape (r, r)
        The certified set on the first r states.
    b : array_like, shape (k, n)
    u_max : array_like, shape (p,)
    D : array_like, shape (r, q)
        How w enters the first r states (for the greedy signs).
    """
    R = np.ascontiguousarray(R, dtype=float)
    D = np.asarray(D, dtype=float).reshape(R.shape[0], -1)
    return EllipsoidMonitor(
        R,
        np.ascontiguousarray(np.atleast_2d(b), dtype=float),
        np.ascontiguousarray(np.atleast_1d(u_max), dtype=float),
        np.ascontiguousarray(R @ D),
    )
