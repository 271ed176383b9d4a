"""Monitors of the falsification harness (:mod:`ccbook.loops._batch`): what a run must not leave.

:class:`EllipsoidMonitor` is the common case: the level xᵀRx of ℰ(R) on (part of) the plant state, the
faces b x ≤ 1, |u_j| ≤ u_max,j on the law's output, and the greedy disturbance w = sign(xᵀRD) (the sign
that raises xᵀRx fastest). A case with another certificate writes its own monitor class with the same
three functions (the OMR's product of ellipsoids, chapter 4's interval coordinates).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ccbook.sim._kernels import kernel

__all__ = ["EllipsoidMonitor", "ellipsoid_monitor", "largest_face", "block_level", "block_face", "nested"]


@kernel
def largest_face(b, x):
    """max_i b_i x over the faces b (k, m) on the first m entries of x (−∞ without faces)."""
    top = -np.inf
    for i in range(b.shape[0]):
        acc = 0.0
        for j in range(b.shape[1]):
            acc += b[i, j] * x[j]
        top = max(top, acc)
    return top


@kernel(inline=True)
def block_level(R, x, o):
    """zᵀ R z for the block z = x[o : o + r] of x, R (r, r) a tuple of r tuples of floats.

    The sums in the order of ``quadratic`` (Σ_a z_a Σ_c R_ac z_c), so the value is the same to the bit.
    """
    acc = 0.0
    for a in range(len(R)):
        Ra = R[a]
        row = 0.0
        for c in range(len(Ra)):
            row += Ra[c] * x[o + c]
        acc += x[o + a] * row
    return acc


@kernel
def block_face(F, x, o):
    """max_i F_i z for the block z = x[o:] of x and the faces F (a tuple of rows; None: none, −∞)."""
    top = -np.inf
    if F is None:
        return top
    for i in range(len(F)):
        Fi = F[i]
        acc = 0.0
        for c in range(len(Fi)):
            acc += Fi[c] * x[o + c]
        top = max(top, acc)
    return top


@kernel
def ellipsoid_checks(mon, t, x, sig, out):
    """The level xᵀRx and max_i b_i x (−∞ without faces)."""
    out[0] = block_level(mon.R, x, 0)
    out[1] = block_face(mon.b, x, 0)


@kernel
def ellipsoid_input(mon, u, sig):
    """max_j |u_j| / u_max,j (0 for a law without inputs)."""
    return largest_ratio(mon.u_max, u)


@kernel
def largest_ratio(u_max, u):
    """max_j |u_j| / u_max,j for the bounds ``u_max`` (a tuple of floats; None: no input, 0)."""
    top = 0.0
    if u_max is None:
        return top
    for j in range(len(u_max)):
        top = max(top, abs(u[j]) / u_max[j])
    return top


@kernel
def ellipsoid_greedy(mon, t, x, sig, g):
    """g_j = sign((xᵀ R D)_j): the disturbance that raises xᵀRx fastest."""
    greedy_signs(mon.DR, x, g)


@kernel
def greedy_signs(DR, x, g):
    """g_j = sign(Σ_i x_i DR_j,i) for the rows DR_j (tuples of floats; None: no disturbance, nothing)."""
    if DR is None:
        return
    for j in range(len(DR)):
        DRj = DR[j]
        acc = 0.0
        for i in range(len(DRj)):
            acc += x[i] * DRj[i]
        g[j] = 1.0 if acc > 0 else (-1.0 if acc < 0 else 0.0)


class EllipsoidMonitor(NamedTuple):
    """ℰ(R) (R (r, r) on the first r states), faces b (k, n), u_max (p,), DR = (R D)ᵀ (q, r).

    As tuples of floats, nested as the arrays (None for an empty one: no faces, no input, no
    disturbance; numba has no empty tuple to index), so that a compiled call reads them
    without reference counting (arrays in its arguments cost two atomic operations each per call, in
    a function that calls another; :mod:`ccbook.loops._batch`).
    """

    R: tuple
    b: tuple | None
    u_max: tuple | None
    DR: tuple | None
    checks = ellipsoid_checks
    input = ellipsoid_input
    greedy = ellipsoid_greedy


def nested(values) -> tuple:
    """A tuple of floats nested as the array ``values`` (a float for a 0-d array)."""
    values = np.asarray(values, dtype=float)
    return tuple(nested(v) for v in values) if values.ndim else float(values)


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
    R = np.asarray(R, dtype=float)
    D = np.asarray(D, dtype=float).reshape(R.shape[0], -1)
    b = np.atleast_2d(np.asarray(b, dtype=float))
    u_max = np.atleast_1d(np.asarray(u_max, dtype=float))
    return EllipsoidMonitor(nested(R), *(nested(a) if a.size else None for a in (b, u_max, (R @ D).T)))
