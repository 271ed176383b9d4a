"""What the falsification hooks of the cases share: the certified-loop record and vectorised pieces.

``Case.falsify_model(setting, design)`` returns a :class:`~ccbook.sim.batch.BatchModel` (see the
:class:`ccbook.cases.base.Case` docstring for the hook); each case's ``batch`` module builds it, most of
them with :func:`certified_model` (the certified set, where runs may start, the constraints, the step and
horizon), the vectorised right-hand sides :func:`linear_rhs` and :func:`batch_rhs` and the ISM law
:func:`ism_law`. :class:`RhsPlant` is a user's right-hand side as a simulation plant.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi.record import Design
from ccbook.methods.ism.batch import BatchIsm
from ccbook.methods.ism.law import design_law
from ccbook.sim.batch import BatchModel, clip, ellipsoid_boundary

__all__ = ["RhsPlant", "batch_rhs", "ism_law", "linear_rhs", "certified_model"]


class RhsPlant:
    """A user's right-hand side ``f(t, x, u, w)`` as a simulation plant (the plant protocol: ``n``).

    With ``u_max`` the input is saturated, |u_j| ≤ u_max, before f sees it (as in :class:`LinearPlant`).
    """

    def __init__(self, f, n: int, u_max: float | None = None):
        self.f, self.n, self.u_max = f, int(n), u_max

    def __call__(self, t, x, u, w) -> tuple:
        """f(t, x, σ(u), w) as a tuple of floats."""
        m = self.u_max
        if m is not None:
            u = tuple(m if v > m else (-m if v < -m else v) for v in u)
        return tuple(float(v) for v in self.f(t, x, u, w))


def batch_rhs(f, u_max):
    """The vectorised ``rhs(X, U, W, theta)`` of a user's f(t, x, u, w): one call per run, σ(u) applied.

    The batch engine passes no time; f is called at t = 0 (time-invariant plants only).
    """

    def rhs(X, U, W, theta):
        Us = clip(U, u_max)
        return np.array([f(0.0, tuple(x), tuple(u), tuple(w)) for x, u, w in zip(X, Us, W)], dtype=float)

    return rhs


def ism_law(case, setting: Mapping[str, Any], design: Design):
    """``law(runs, step)``: a fresh vectorised law (14) of an ISM design, its integral stepped at ``step``."""
    d = case.problem(setting, design.form)
    mode = setting["controller"] if setting["controller"].startswith("ism") else "ism"

    def law(runs, step):
        return design_law(BatchIsm, d, design, r=setting["r"], dt=step, mode=mode, tau=setting["tau"])

    return law


def linear_rhs(A, B, u_max, D=None):
    """The vectorised ``rhs(X, U, W, theta)`` of ẋ = Ax + Bσ(u) (+ Dw), |σ(u)_j| ≤ u_max."""

    def rhs(X, U, W, theta):
        dX = X @ A.T + clip(U, u_max) @ B.T
        return dX if D is None else dX + W @ D.T

    return rhs


def certified_model(case, setting: Mapping[str, Any], design: Design, *, x0="z0", starts=None, **fields):
    """The :class:`BatchModel` of a case's certified loop, with the fields every hook shares.

    ℰ(R) of ``design`` (runs start on its boundary unless ``starts`` is given), the case's faces
    b x ≤ 1, |u| ≤ u_max, the engine step, the horizon and the setting come from ``case`` and
    ``setting``; ``x0`` names the initial-state parameter and ``fields`` holds the rest (``D``,
    ``w_max``, ``rhs``, ``controller``, ...).
    """
    R = design.matrices["R"]
    return BatchModel(
        name=case.name,
        x0=np.asarray(setting[x0], float),
        R=R,
        starts=(lambda rng, count: ellipsoid_boundary(R, rng, count)) if starts is None else starts,
        b=case.polytope(setting).b,
        u_max=np.array([setting["u_max"]]),
        dt=setting["dt"],
        t_final=setting["t_final"],
        setting=dict(setting),
        **fields,
    )
