"""Disturbance signals w(t, x) for the simulation engine.

A disturbance is a callable ``w(t, x) -> tuple of q floats``. It may depend on the state, which is
how the worst-case disturbances of the certificate tests are written: the one that pushes the
Lyapunov function up fastest.
"""

from __future__ import annotations

import math

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.validation import as_bound, as_matrix, as_nonnegative, as_vector

__all__ = ["Zero", "Constant", "Sinusoid", "WorstCase", "RandomPiecewise"]


class Zero:
    """w = 0 in R^q (q = 0 gives the empty tuple)."""

    def __init__(self, q: int = 0):
        self.q = int(q)
        self._w = (0.0,) * self.q

    def __call__(self, t: float, x: tuple) -> tuple:
        """The disturbance w(t) at the state x."""
        return self._w


class Constant:
    """w = value (a vector of q floats)."""

    def __init__(self, value):
        self._w = tuple(float(v) for v in as_vector("value", value))
        self.q = len(self._w)

    def __call__(self, t: float, x: tuple) -> tuple:
        """The disturbance w(t) at the state x."""
        return self._w


class Sinusoid:
    """w_j(t) = amplitude_j sin(omega_j t + phase_j) + bias_j, e.g. 2 sin 2t + 2 in section 3.4.

    The bound ``sup |w_j| = |amplitude_j| + |bias_j|`` is available as ``bound``.
    """

    def __init__(self, amplitude, omega, bias=0.0, *, phase=0.0):
        given = {"amplitude": amplitude, "omega": omega, "bias": bias, "phase": phase}
        vectors = [as_vector(name, value) for name, value in given.items()]
        try:
            parts = np.broadcast_arrays(*vectors)
        except ValueError:
            raise InvalidInput(
                "amplitude", amplitude, "omega, bias and phase must match its length"
            ) from None
        self._terms = tuple(zip(*(tuple(float(v) for v in arr) for arr in parts)))
        self.q = len(self._terms)
        self.bound = np.abs(parts[0]) + np.abs(parts[2])

    def __call__(self, t: float, x: tuple) -> tuple:
        """The disturbance w(t) at the state x."""
        if self.q == 1:
            a, om, b, ph = self._terms[0]
            return (a * math.sin(om * t + ph) + b,)
        return tuple([a * math.sin(om * t + ph) + b for a, om, b, ph in self._terms])

    def samples(self, t) -> np.ndarray:
        """w(t_k) on a time grid t of shape (N,), shape (N, q) (the same operations, vectorised)."""
        t = np.asarray(t, dtype=float)
        return np.column_stack([a * np.sin(om * t + ph) + b for a, om, b, ph in self._terms])


class WorstCase:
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
        self._rows = tuple(tuple(float(v) for v in row) for row in G)
        self._bound = tuple(float(v) for v in lim)

    def __call__(self, t: float, x: tuple) -> tuple:
        """The disturbance w(t) at the state x."""
        out = []
        for row, m in zip(self._rows, self._bound):
            s = sum(a * b for a, b in zip(row, x))
            out.append(m if s > 0 else (-m if s < 0 else 0.0))
        return tuple(out)


class RandomPiecewise:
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
        self._values = tuple(tuple(float(v) for v in row) for row in draws)
        self._hold = float(hold)
        self.q = hi.size

    def __call__(self, t: float, x: tuple) -> tuple:
        """The disturbance w(t) at the state x."""
        return self._values[int(t / self._hold) % len(self._values)]

    def samples(self, t) -> np.ndarray:
        """w(t_k) on a time grid t ≥ 0 of shape (N,), shape (N, q)."""
        index = (np.asarray(t, dtype=float) / self._hold).astype(np.int64) % len(self._values)
        return np.array(self._values, dtype=float).reshape(len(self._values), self.q)[index]
