"""Disturbance signals w(t, x) for the simulation engine.

A disturbance is a callable ``w(t, x) -> tuple of q floats``. It may depend on the state, which is
how the worst-case disturbances of the certificate tests are written: the one that pushes the
Lyapunov function up fastest. Each one here is written once, as a kernel (:mod:`ccbook.sim._kernels`):
its numbers are ``w.kernel`` and one compiled function computes its value, in the compiled loops and
(uncompiled) when the engine calls it.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_bound, as_matrix, as_nonnegative, as_vector
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelDisturbance, kernel

__all__ = [
    "Zero",
    "Constant",
    "Sinusoid",
    "WorstCase",
    "RandomPiecewise",
    "ConstantModel",
    "SinusoidModel",
    "WorstModel",
    "PiecewiseModel",
]


@kernel
def constant_value(dist, t, x, w):
    """W = the constant vector ``dist.w`` (empty for q = 0)."""
    value = dist.w
    for j in range(w.shape[0]):
        w[j] = value[j]


class ConstantModel(NamedTuple):
    """The numbers of :class:`Zero` and :class:`Constant`: the vector w (q,)."""

    w: np.ndarray
    value = constant_value


class Zero(KernelDisturbance):
    """w = 0 in R^q (q = 0 gives the empty tuple).

    Parameters
    ----------
    q : int
        The number of disturbance channels.
    """

    def __init__(self, q: int = 0):
        self.q = int(q)
        self.kernel = ConstantModel(np.zeros(self.q))


class Constant(KernelDisturbance):
    """w = value (a vector of q floats).

    Parameters
    ----------
    value : array_like, shape (q,)
        The constant disturbance, finite.
    """

    def __init__(self, value):
        w = as_vector("value", value)
        self.q = w.size
        self.kernel = ConstantModel(np.array(w, dtype=float))


@kernel
def sinusoid_value(dist, t, x, w):
    """w_j = a_j sin(ω_j t + φ_j) + b_j."""
    a, omega, phase, bias = dist.amplitude, dist.omega, dist.phase, dist.bias
    for j in range(w.shape[0]):
        w[j] = a[j] * math.sin(omega[j] * t + phase[j]) + bias[j]


class SinusoidModel(NamedTuple):
    """The numbers of :class:`Sinusoid`: amplitude, omega, bias, phase (q,) each."""

    amplitude: np.ndarray
    omega: np.ndarray
    bias: np.ndarray
    phase: np.ndarray
    value = sinusoid_value


class Sinusoid(KernelDisturbance):
    """w_j(t) = amplitude_j sin(omega_j t + phase_j) + bias_j, e.g. 2 sin 2t + 2 in section 3.4.

    The bound ``sup |w_j| = |amplitude_j| + |bias_j|`` is available as ``bound``.

    Parameters
    ----------
    amplitude, omega, bias, phase : float or array_like, shape (q,)
        a_j, ω_j [rad/s], b_j and φ_j [rad] of each channel; scalars broadcast to the longest.

    Raises
    ------
    InvalidInput
        If the four do not broadcast to one length.
    """

    def __init__(self, amplitude, omega, bias=0.0, *, phase=0.0):
        given = {"amplitude": amplitude, "omega": omega, "bias": bias, "phase": phase}
        vectors = [as_vector(name, value) for name, value in given.items()]
        try:
            parts = [np.array(v, dtype=float) for v in np.broadcast_arrays(*vectors)]
        except ValueError:
            raise InvalidInput(
                "amplitude", amplitude, "omega, bias and phase must match its length"
            ) from None
        self.q = parts[0].size
        self.bound = np.abs(parts[0]) + np.abs(parts[2])
        self.kernel = SinusoidModel(*parts)

    def samples(self, t) -> np.ndarray:
        """w(t_k) on a time grid t of shape (N,), shape (N, q) (the same operations, vectorised).

        Parameters
        ----------
        t : array_like, shape (N,)
            Times [s].

        Returns
        -------
        ndarray, shape (N, q)
        """
        t = np.asarray(t, dtype=float)
        k = self.kernel
        return np.column_stack([a * np.sin(om * t + ph) + b for a, om, b, ph in zip(*k[:4])])


@kernel
def worst_value(dist, t, x, w):
    """w_j = bound_j · sign((G x)_j) (0 where (G x)_j = 0)."""
    G, bound = dist.G, dist.bound
    for j in range(G.shape[0]):
        s = 0.0
        for i in range(G.shape[1]):
            s += G[j, i] * x[i]
        m = bound[j]
        w[j] = m if s > 0 else (-m if s < 0 else 0.0)


class WorstModel(NamedTuple):
    """The numbers of :class:`WorstCase`: G (q, n) and the bound (q,)."""

    G: np.ndarray
    bound: np.ndarray
    value = worst_value


class WorstCase(KernelDisturbance):
    """w_j = bound_j · sign((G x)_j): the bounded input that maximises the rate of xᵀRx.

    Parameters
    ----------
    G : array_like, shape (q, n)
        Typically Dᵀ R for V = xᵀ R x and ẋ = … + D w (then dV/dt gains 2 xᵀ R D w).
    bound : float or array_like, shape (q,)
    """

    def __init__(self, G, bound):
        G = as_matrix("G", G)
        self.q = G.shape[0]
        lim = as_bound("bound", bound, self.q, positive=False)
        for v in lim:
            as_nonnegative("bound", v)
        self.kernel = WorstModel(np.ascontiguousarray(G, dtype=float), np.array(lim, dtype=float))


@kernel
def piecewise_value(dist, t, x, w):
    """W = row ⌊t / hold⌋ (mod the table's length) of the drawn table."""
    values = dist.values
    row = int(t / dist.hold) % values.shape[0]
    for j in range(w.shape[0]):
        w[j] = values[row, j]


class PiecewiseModel(NamedTuple):
    """The numbers of :class:`RandomPiecewise`: the drawn values (count, q) and the hold."""

    values: np.ndarray
    hold: float
    value = piecewise_value


class RandomPiecewise(KernelDisturbance):
    """Piecewise-constant random w with |w_j| ≤ bound_j, a new value every ``hold`` seconds.

    Parameters
    ----------
    bound : float or array_like, shape (q,)
    hold : float
        Seconds between changes.
    rng : numpy.random.Generator
    t_final : float
        Length of the pre-drawn sequence (values repeat periodically after it).
    lower : float or array_like, optional
        Lower bound (default −bound).
    """

    def __init__(self, bound, hold: float, rng: np.random.Generator, *, t_final: float, lower=None):
        hi = np.atleast_1d(np.asarray(bound, dtype=float))
        lo = -hi if lower is None else np.broadcast_to(np.asarray(lower, dtype=float), hi.shape)
        if np.any(~np.isfinite(hi)) or np.any(lo > hi):
            raise InvalidInput("bound", bound, "needs finite bounds with lower ≤ upper")
        if not hold > 0:
            raise InvalidInput("hold", hold, "must be positive")
        count = int(math.ceil(t_final / hold)) + 1
        draws = rng.uniform(lo, hi, size=(count, hi.size))
        self.q = hi.size
        self.kernel = PiecewiseModel(np.ascontiguousarray(draws, dtype=float), float(hold))

    def samples(self, t) -> np.ndarray:
        """w(t_k) on a time grid t ≥ 0 of shape (N,), shape (N, q).

        Parameters
        ----------
        t : array_like, shape (N,)
            Times ≥ 0 [s].

        Returns
        -------
        ndarray, shape (N, q)
        """
        values, hold = self.kernel
        index = (np.asarray(t, dtype=float) / hold).astype(np.int64) % len(values)
        return values[index]
