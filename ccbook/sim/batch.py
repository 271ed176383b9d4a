"""Vectorised closed loops: the per-case hook of :mod:`ccbook.studies.falsification`.

A case describes its certified closed loop once, as a :class:`BatchModel`, and the harness steps
many runs together: states are arrays of shape (runs, n), one row per run. Everything here is numpy
on whole arrays; a law or a plant is a function of those arrays.

The controller protocol (vectorised): ``law = model.controller(runs, dt)`` (dt: the step the law is
called with, which a law with an internal integral, such as the ISM (16), must use) returns an object with
``reset(X0)`` (X0 of shape (runs, n)) and ``__call__(t, X) -> U`` of shape (runs, p), called once per
step, its output held over the step (as in :func:`ccbook.sim.engine.simulate`). A sampled law also
exposes ``updated``, a boolean array (runs,) of the runs that received a new value at that call.
A law with a state that restarts (the interval predictor of chapter 4, restarted at every sample) may
also define ``jump(t, X) -> X or None``, called before the law at every step: the state after the
restart (None when nothing restarts at t).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["BatchModel", "clip", "ellipsoid_boundary"]


def clip(U: np.ndarray, u_max) -> np.ndarray:
    """σ of (9), elementwise: U clipped to [−u_max, u_max] (u_max broadcast over the last axis)."""
    lim = np.asarray(u_max, dtype=float)
    return np.minimum(np.maximum(U, -lim), lim)


@dataclass(frozen=True, kw_only=True)
class BatchModel:
    """What the harness needs to attack one certified design.

    Attributes
    ----------
    name : str
        Case name.
    x0 : ndarray, shape (n,)
        The design's initial state.
    R : ndarray, shape (n, n)
        The certified (invariant) set ℰ(R) = {x : xᵀRx ≤ 1} that no run may leave.
    starts : callable
        ``starts(rng, count) -> ndarray (count, n)``: points on the boundary of the set of initial
        states the theorem covers (ℰ(R) itself, or e.g. ℰ(R) − ℰ(R_s) in chapter 5).
    b : ndarray, shape (k, n)
        State constraints b x ≤ 1.
    u_max : ndarray, shape (p,)
        The input bound the certificate promises (|u| ≤ u_max, before any actuator saturation).
    D : ndarray, shape (n, q)
        Where the disturbance enters; ``w_max`` its bound (‖w‖_∞ ≤ w_max). q = 0: no disturbance.
    w_max : float
    rhs : callable
        ``rhs(X, U, W, theta) -> dX``, arrays (runs, n), (runs, p), (runs, q), (runs, m).
    controller : callable
        ``controller(runs, dt)``: a fresh vectorised law called every dt (module notes).
    thetas : sequence of tuple
        Extreme values of the m uncertain parameters (each run takes one of them); () if m = 0.
    dt, t_final : float
        The case's engine step (explicit Euler, as its simulations) and horizon.
    h_min : float or None
        Minimum inter-update time a sampled law promises.
    checks : dict of str → callable
        Further conclusions of the theorem, each ``f(X) -> (runs,)`` that must stay ≤ 1 at every step
        (e.g. the enclosure x̲ ≤ x ≤ x̄ of chapter 4); reported under their own names. Default none.
    greedy : callable or None
        ``greedy(X) -> (runs, q)`` signs of the worst-case w; default sign(Dᵀ R x).
    setting : dict
        The case parameters, for the report.
    """

    name: str
    x0: np.ndarray
    R: np.ndarray
    starts: Callable[[np.random.Generator, int], np.ndarray]
    b: np.ndarray
    u_max: np.ndarray
    D: np.ndarray
    w_max: float
    rhs: Callable[..., np.ndarray]
    controller: Callable[[int], object]
    thetas: Sequence[tuple] = ()
    dt: float = 1e-3
    t_final: float = 10.0
    h_min: float | None = None
    checks: Mapping[str, Callable[[np.ndarray], np.ndarray]] = field(default_factory=dict)
    greedy: Callable[[np.ndarray], np.ndarray] | None = None
    setting: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        """State dimension."""
        return int(self.R.shape[0])

    @property
    def q(self) -> int:
        """Disturbance dimension."""
        return int(self.D.shape[1])

    def level(self, X: np.ndarray) -> np.ndarray:
        """xᵀRx per row of X (runs, n)."""
        return np.einsum("ij,ij->i", X @ self.R, X)

    def constraint(self, X: np.ndarray) -> np.ndarray:
        """max_i b_i x per row (≤ 1 inside the constraints)."""
        return np.max(X @ self.b.T, axis=1) if self.b.size else np.full(X.shape[0], -np.inf)


def ellipsoid_boundary(R: np.ndarray, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` random points on the boundary of ℰ(R), shape (count, n)."""
    R = np.asarray(R, dtype=float)
    dirs = rng.standard_normal((count, R.shape[0]))
    return dirs / np.sqrt(np.einsum("ij,jk,ik->i", dirs, R, dirs))[:, None]
