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
from ccbook.methods.sampled.batch import BatchSwitched
from ccbook.methods.sampled.trigger import erosion_boundary
from ccbook.sim.batch import BatchModel, clip, ellipsoid_boundary
from ccbook.sim.plants import EtExamplePlant

__all__ = ["pendulum_model", "saturation_model", "et_model", "BatchSaturated"]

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


def pendulum_model(case, params: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R), the vectorised pendulum (26) and the law (14).

    The uncertain δ_p takes its extremes ±δ̄ (δ̄ = |delta_p|, the design bound); w enters through D
    with |w| ≤ w̄. The law is ``params["controller"]`` when it is an ISM law, else ``"ism"``.
    """
    d, plant = case.problem(params, design.form), case.plant(params)
    mode = params["controller"] if params["controller"].startswith("ism") else "ism"
    R, r, J, c, u_max = design.matrices["R"], params["r"], plant.J, plant.c, params["u_max"]
    d1, d2 = plant.d1, plant.d2
    gain, u0max, dt = d.gain(design), design.scalars["u0max"], params["dt"]

    def law(runs, step):
        K = design.matrices["K"]
        return BatchIsm(
            K,
            d.G,
            d.Abar,
            Bbar=d.Bbar,
            F=d.F,
            r=r,
            u0max=u0max,
            gain=gain,
            dt=step,
            mode=mode,
            tau=params["tau"],
        )

    def rhs(Z, U, W, theta):
        x1, w, out = Z[:, 0], W[:, 0], np.empty_like(Z)
        out[:, 0] = Z[:, 1] + d1 * w if d1 else Z[:, 1]
        out[:, 1] = clip(U[:, 0], u_max) / J - (c + theta[:, 0]) * np.sin(x1) + d2 * w
        out[:, 2] = r - x1
        return out

    dbar = abs(params["delta_p"])
    return BatchModel(
        name=case.name,
        x0=np.asarray(params["z0"], float),
        R=R,
        starts=lambda rng, count: ellipsoid_boundary(R, rng, count),
        b=case.polytope(params).b,
        u_max=np.array([u_max]),
        D=np.array([[d1], [d2], [0.0]]),
        w_max=params["w_bar"],
        rhs=rhs,
        controller=law,
        thetas=((-dbar,), (dbar,)),
        dt=dt,
        t_final=params["t_final"],
        setting=dict(params),
    )


def saturation_model(case, params: Mapping[str, Any], design: Design, *, A, B) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R) and the loop ẋ = Ax + Bσ(Kx), vectorised (no w)."""
    R, u_max = design.matrices["R"], params["u_max"]

    def rhs(X, U, W, theta):
        return X @ A.T + clip(U, u_max) @ B.T

    return BatchModel(
        name=case.name,
        x0=np.asarray(params["x0"], float),
        R=R,
        starts=lambda rng, count: ellipsoid_boundary(R, rng, count),
        b=case.polytope(params).b,
        u_max=np.array([u_max]),
        D=np.zeros((2, 0)),
        w_max=0.0,
        rhs=rhs,
        controller=lambda runs, step: BatchSaturated(design.matrices["K"], u_max),
        dt=params["dt"],
        t_final=params["t_final"],
        setting=dict(params),
    )


def et_model(case, params: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the law (68) vectorised."""
    R, u_max = design.matrices["R"], params["u_max"]
    radius = design.scalars["varepsilon"] if design.form == "valid" else design.scalars["varepsilon"] ** 0.5
    edge = erosion_boundary(R, radius, 720)

    def starts(rng, count):
        pool = edge if len(edge) else np.asarray(params["x0"], float)[None, :]
        return pool[rng.integers(0, len(pool), count)]

    def rhs(X, U, W, theta):
        x1, x2, w = X[:, 0], X[:, 1], W[:, 0]
        return np.column_stack([-x1 + (1.0 + x1) * x2 + w, (2.0 * x1 - 1.0) * x2 + U[:, 0] + w])

    def law(runs, step):
        K, K2, P = (design.matrices[k] for k in ("K", "K2", "P"))
        h = {"h_min": params["h_min"], "h_bar": design.scalars["h_bar"]}
        return BatchSwitched(K, K2, u_max, R=R, B=B_ET, rho=params["rho"], P=P, **h)

    return BatchModel(
        name=case.name,
        x0=np.asarray(params["x0"], float),
        R=R,
        starts=starts,
        b=case.polytope(params).b,
        u_max=np.array([u_max]),
        D=D_ET,
        w_max=params["w_max"],
        rhs=rhs,
        controller=law,
        dt=params["dt"],
        t_final=params["t_final"],
        h_min=params["h_min"],
        setting=dict(params),
    )
