"""The falsification hooks of the cases: each certified loop as a :class:`~ccbook.sim.batch.BatchModel`.

``Case.falsify_model(params, design)`` delegates here (see the :class:`ccbook.cases.base.Case`
docstring for the hook): the certified set, where runs may start, the constraints, the vectorised
right-hand side and law, the disturbance input and bound, the extremes of the uncertain parameters.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi.record import Design
from ccbook.methods.ism.batch import BatchIsm
from ccbook.methods.ism.law import design_law
from ccbook.methods.sampled.batch import BatchSwitched
from ccbook.methods.sampled.trigger import erosion_boundary
from ccbook.sim.batch import BatchModel, clip, ellipsoid_boundary
from ccbook.sim.plants import EtExamplePlant

__all__ = [
    "pendulum_model",
    "saturation_model",
    "et_model",
    "BatchSaturated",
    "RhsPlant",
    "batch_rhs",
    "ism_law",
    "linear_rhs",
    "certified_model",
    "linear_ism_model",
]

B_ET, D_ET = EtExamplePlant.B, EtExamplePlant.D


class BatchSaturated:
    """u = σ(Kx) for many runs (the falsification hook's law)."""

    updated = None

    def __init__(self, K, u_max):
        self.Kt, self.u_max = np.asarray(K, float).T, u_max

    def reset(self, X0) -> None:
        """Nothing is held."""

    def __call__(self, t, X):
        """U = σ(KX), shape (runs, p)."""
        return clip(X @ self.Kt, self.u_max)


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


def ism_law(case, params: Mapping[str, Any], design: Design):
    """``law(runs, step)``: a fresh vectorised law (14) of an ISM design, its integral stepped at ``step``."""
    d = case.problem(params, design.form)
    mode = params["controller"] if params["controller"].startswith("ism") else "ism"

    def law(runs, step):
        return design_law(BatchIsm, d, design, r=params["r"], dt=step, mode=mode, tau=params["tau"])

    return law


def linear_rhs(A, B, u_max, D=None):
    """The vectorised ``rhs(X, U, W, theta)`` of ẋ = Ax + Bσ(u) (+ Dw), |σ(u)_j| ≤ u_max."""

    def rhs(X, U, W, theta):
        dX = X @ A.T + clip(U, u_max) @ B.T
        return dX if D is None else dX + W @ D.T

    return rhs


def certified_model(case, params: Mapping[str, Any], design: Design, *, x0="z0", starts=None, **fields):
    """The :class:`BatchModel` of a case's certified loop, with the fields every hook shares.

    ℰ(R) of ``design`` (runs start on its boundary unless ``starts`` is given), the case's faces
    b x ≤ 1, |u| ≤ u_max, the engine step, the horizon and the setting come from ``case`` and
    ``params``; ``x0`` names the initial-state parameter and ``fields`` holds the rest (``D``,
    ``w_max``, ``rhs``, ``controller``, ...).
    """
    R = design.matrices["R"]
    return BatchModel(
        name=case.name,
        x0=np.asarray(params[x0], float),
        R=R,
        starts=(lambda rng, count: ellipsoid_boundary(R, rng, count)) if starts is None else starts,
        b=case.polytope(params).b,
        u_max=np.array([params["u_max"]]),
        dt=params["dt"],
        t_final=params["t_final"],
        setting=dict(params),
        **fields,
    )


def linear_ism_model(case, params: Mapping[str, Any], design: Design, *, A, B, C, D, f=None) -> BatchModel:
    """The falsification hook of an ISM design of ẋ = Ax + Bσ(u) + Dw (or f), ẋ_r = r − Cx."""
    r, n = params["r"], A.shape[0]
    plant = batch_rhs(f, params["u_max"]) if f is not None else linear_rhs(A, B, params["u_max"], D)

    def rhs(Z, U, W, theta):
        return np.hstack([plant(Z[:, :n], U, W, theta), r - Z[:, :n] @ C.T])

    D_z = np.vstack([D, np.zeros((C.shape[0], D.shape[1]))])
    law = ism_law(case, params, design)
    return certified_model(case, params, design, D=D_z, w_max=params["w_bar"], rhs=rhs, controller=law)


def pendulum_model(case, params: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of :mod:`ccbook.studies.falsification`: ℰ(R), the vectorised pendulum (26) and the law (14).

    The uncertain δ_p takes its extremes ±δ̄ (δ̄ = |delta_p|, the design bound); w enters through D
    with |w| ≤ w̄. The law is ``params["controller"]`` when it is an ISM law, else ``"ism"``.
    """
    plant = case.plant(params)
    r, J, c, u_max = params["r"], plant.J, plant.c, params["u_max"]
    d1, d2 = plant.d1, plant.d2

    def rhs(Z, U, W, theta):
        x1, w, out = Z[:, 0], W[:, 0], np.empty_like(Z)
        out[:, 0] = Z[:, 1] + d1 * w if d1 else Z[:, 1]
        out[:, 1] = clip(U[:, 0], u_max) / J - (c + theta[:, 0]) * np.sin(x1) + d2 * w
        out[:, 2] = r - x1
        return out

    dbar = abs(params["delta_p"])
    return certified_model(
        case,
        params,
        design,
        D=np.array([[d1], [d2], [0.0]]),
        w_max=params["w_bar"],
        rhs=rhs,
        controller=ism_law(case, params, design),
        thetas=((-dbar,), (dbar,)),
    )


def saturation_model(case, params: Mapping[str, Any], design: Design, *, A, B, f=None) -> BatchModel:
    """The falsification hook: ℰ(R) and the loop ẋ = Ax + Bσ(Kx) (or f), vectorised (no w)."""
    u_max = params["u_max"]
    return certified_model(
        case,
        params,
        design,
        x0="x0",
        D=np.zeros((A.shape[0], 0)),
        w_max=0.0,
        rhs=linear_rhs(A, B, u_max) if f is None else batch_rhs(f, u_max),
        controller=lambda runs, step: BatchSaturated(design.matrices["K"], u_max),
    )


def et_model(case, params: Mapping[str, Any], design: Design, *, B=B_ET, D=D_ET, rhs=None) -> BatchModel:
    """The hook of the falsification harness: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the law (68) vectorised.

    ``B``, ``D`` and the vectorised ``rhs(X, U, W, theta)`` default to the section 5.4 plant.
    """
    R, u_max = design.matrices["R"], params["u_max"]
    radius = design.scalars["varepsilon"] if design.form == "valid" else design.scalars["varepsilon"] ** 0.5
    edge = erosion_boundary(R, radius, 720)

    def starts(rng, count):
        pool = edge if len(edge) else np.asarray(params["x0"], float)[None, :]
        return pool[rng.integers(0, len(pool), count)]

    def section54(X, U, W, theta):
        x1, x2, w = X[:, 0], X[:, 1], W[:, 0]
        return np.column_stack([-x1 + (1.0 + x1) * x2 + w, (2.0 * x1 - 1.0) * x2 + U[:, 0] + w])

    def law(runs, step):
        K, K2, P = (design.matrices[k] for k in ("K", "K2", "P"))
        h = {"h_min": params["h_min"], "h_bar": design.scalars["h_bar"]}
        return BatchSwitched(K, K2, u_max, R=R, B=B, rho=params["rho"], P=P, **h)

    return certified_model(
        case,
        params,
        design,
        x0="x0",
        starts=starts,
        D=D,
        w_max=params["w_max"],
        rhs=section54 if rhs is None else rhs,
        controller=law,
        h_min=params["h_min"],
    )
