"""What the falsification harness needs to attack one design: a case's hook returns a :class:`BatchModel`.

A case describes its certified closed loop once, with the same plant and law kernels its simulations
run (:mod:`ccbook.sim._kernels`), plus a monitor kernel that reads the theorem's conclusions off a run
(:mod:`ccbook.loops._batch`), where runs may start, and the bounds of the disturbance.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ccbook.sim._kernels import python

__all__ = ["BatchModel", "ellipsoid_boundary"]


@dataclass(frozen=True, kw_only=True)
class BatchModel:
    """The attack surface of one design.

    Attributes
    ----------
    name : str
        Case name.
    x0 : ndarray, shape (n,)
        The design's initial state (in the plant's coordinates).
    starts : callable
        ``starts(rng, count) -> ndarray (count, n)``: points on the boundary of the set of initial
        states the theorem covers (ℰ(R) itself, or e.g. ℰ(R) − ℰ(R_s) in chapter 5).
    b : ndarray, shape (k, n)
        State constraints b x ≤ 1 (the extreme starts are pulled back inside them).
    plants : sequence of KernelPlant
        The plant at each extreme of the uncertain parameters (one plant if none is uncertain).
    thetas : sequence of tuple
        The uncertain parameters' values of each plant (for the report); () if none is uncertain.
    law : callable
        ``law(dt) -> KernelLaw``: a fresh law for the step dt (a law with an integral, such as the ISM
        (16), accumulates it with the step it is called with).
    monitor : NamedTuple
        The monitor kernel (:mod:`ccbook.loops._batch`): level, constraints, further checks, input,
        greedy signs.
    w_bound, w_offset : ndarray, shape (q,)
        w = w_offset + w_bound ⊙ s with |s_j| ≤ 1: the disturbance at its extremes.
    dt, t_final : float
        The case's engine step (explicit Euler, as its simulations) and horizon.
    h_min : float or None
        Minimum inter-update time a sampled law promises.
    checks : sequence of str
        Names of the monitor's further checks (``out[2:]``), e.g. ``("enclosure",)`` in chapter 4.
    setting : dict
        The case parameters, for the report.
    starts_at : callable or None
        ``starts_at(rng, times) -> ndarray (len(times), n)``: points on the same boundary for runs that
        start at the instants ``times`` (a loop whose reference moves); None: runs start at t = 0.
    start_span : float
        The aimed starts' instants are drawn in [0, start_span) (0 with ``starts_at`` None).
    """

    name: str
    x0: np.ndarray
    starts: Callable[[np.random.Generator, int], np.ndarray]
    b: np.ndarray
    plants: Sequence
    law: Callable[[float], object]
    monitor: tuple
    w_bound: np.ndarray
    w_offset: np.ndarray | None = None
    thetas: Sequence[tuple] = ()
    dt: float = 1e-3
    t_final: float = 10.0
    h_min: float | None = None
    checks: Sequence[str] = ()
    setting: Mapping = field(default_factory=dict)
    starts_at: Callable[[np.random.Generator, np.ndarray], np.ndarray] | None = None
    start_span: float = 0.0

    @property
    def n(self) -> int:
        """State dimension."""
        return int(np.size(self.x0))

    @property
    def q(self) -> int:
        """Disturbance dimension."""
        return int(np.size(self.w_bound))

    def observe(self, X, t: float = 0.0) -> np.ndarray:
        """The monitor's checks (level, constraint, further checks) of each row of X (runs, n) at t.

        Computed by the monitor kernel itself (in plain Python), with no law signals (shape (runs, 2 + e)).

        Parameters
        ----------
        X : array_like, shape (runs, n)
            One state per run.
        t : float
            The time [s].

        Returns
        -------
        ndarray, shape (runs, 2 + e)
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        out = np.empty((X.shape[0], 2 + len(self.checks)))
        check = python(type(self.monitor).checks)
        for row, x in enumerate(X):
            check(self.monitor, float(t), x, np.zeros(0), out[row])
        return out

    def level(self, X) -> np.ndarray:
        """The certified set's level of each row of X (≤ 1 inside), shape (runs,).

        Parameters
        ----------
        X : array_like, shape (runs, n)

        Returns
        -------
        ndarray, shape (runs,)
        """
        return self.observe(X)[:, 0]

    def constraint(self, X) -> np.ndarray:
        """max_i b_i x of each row of X (≤ 1 inside the constraints), shape (runs,).

        Parameters
        ----------
        X : array_like, shape (runs, n)

        Returns
        -------
        ndarray, shape (runs,)
        """
        return self.observe(X)[:, 1]


def ellipsoid_boundary(R: np.ndarray, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` random points on the boundary of ℰ(R), shape (count, n)."""
    R = np.asarray(R, dtype=float)
    dirs = rng.standard_normal((count, R.shape[0]))
    return dirs / np.sqrt(np.einsum("ij,jk,ik->i", dirs, R, dirs))[:, None]
