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
from ccbook.loops.model import BatchModel, ellipsoid_boundary
from ccbook.loops.monitors import ellipsoid_monitor
from ccbook.methods.ism.law import IsmController, design_law
from ccbook.methods.sampled.batch import BatchSwitched
from ccbook.methods.sampled.trigger import erosion_boundary
from ccbook.sim import batch as numpy_batch
from ccbook.sim.batch import clip
from ccbook.sim.controllers import SaturatedLinear
from ccbook.sim.plants import EtExamplePlant

__all__ = [
    "pendulum_model",
    "saturation_model",
    "et_model",
    "RhsPlant",
    "batch_rhs",
    "ism_law",
    "linear_rhs",
    "certified_model",
    "linear_ism_model",
]

B_ET, D_ET = EtExamplePlant.B, EtExamplePlant.D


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


def ism_law(case, params: Mapping[str, Any], design: Design):
    """``law(step)``: a fresh law (14) of an ISM design, its integral accumulated with ``step``."""
    d = case.problem(params, design.form)
    mode = params["controller"] if params["controller"].startswith("ism") else "ism"

    def law(step):
        return design_law(IsmController, d, design, r=params["r"], dt=step, mode=mode, tau=params["tau"])

    return law


def certified_model(
    case, params: Mapping[str, Any], design: Design, *, plants, law, D, w_max, x0="z0", **fields
) -> BatchModel:
    """The :class:`BatchModel` of a case's certified loop ℰ(R), b x ≤ 1, |u| ≤ u_max, with w through D.

    ℰ(R) of ``design`` (runs start on its boundary), the case's faces b x ≤ 1, |u| ≤ u_max, the engine
    step, the horizon and the setting come from ``case`` and ``params``; ``x0`` names the
    initial-state parameter; ``plants`` and ``law`` are the loop's kernels, ``D`` (n, q) and ``w_max``
    how and how much w enters (``fields``: ``thetas``, ...).
    """
    R = design.matrices["R"]
    b = case.polytope(params).b
    u_max = np.array([params["u_max"]])
    return BatchModel(
        name=case.name,
        x0=np.asarray(params[x0], float),
        starts=lambda rng, count: ellipsoid_boundary(R, rng, count),
        b=b,
        plants=tuple(plants),
        law=law,
        monitor=ellipsoid_monitor(R, b, u_max, D),
        w_bound=np.full(np.shape(D)[1], float(w_max)),
        dt=params["dt"],
        t_final=params["t_final"],
        setting=dict(params),
        **fields,
    )


def linear_ism_model(case, params: Mapping[str, Any], design: Design, *, A, B, C, D, f=None) -> BatchModel:
    """The falsification hook of an ISM design of ẋ = Ax + Bσ(u) + Dw (or f), ẋ_r = r − Cx."""
    D_z = np.vstack([D, np.zeros((C.shape[0], D.shape[1]))])
    law = ism_law(case, params, design)
    plant = case.plant(params)
    return certified_model(case, params, design, plants=(plant,), law=law, D=D_z, w_max=params["w_bar"])


def pendulum_model(case, params: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R), the pendulum (26) and the law (14).

    The uncertain δ_p takes its extremes ±δ̄ (δ̄ = |delta_p|, the design bound: one plant each); w
    enters through D with |w| ≤ w̄. The law is ``params["controller"]`` when it is an ISM law, else
    ``"ism"``.
    """
    dbar = abs(params["delta_p"])
    plants = tuple(case.plant(dict(params, delta_p=d)) for d in (-dbar, dbar))
    d1, d2 = plants[0].d1, plants[0].d2
    return certified_model(
        case,
        params,
        design,
        plants=plants,
        law=ism_law(case, params, design),
        D=np.array([[d1], [d2], [0.0]]),
        w_max=params["w_bar"],
        thetas=((-dbar,), (dbar,)),
    )


def saturation_model(case, params: Mapping[str, Any], design: Design) -> BatchModel:
    """The falsification hook: ℰ(R) and the loop ẋ = Ax + Bσ(Kx) (or the reader's f), no w."""
    u_max, n = params["u_max"], design.matrices["R"].shape[0]
    K = design.matrices["K"]
    return certified_model(
        case,
        params,
        design,
        plants=(case.plant(params),),
        law=lambda step: SaturatedLinear(K, u_max),
        D=np.zeros((n, 0)),
        w_max=0.0,
        x0="x0",
    )


def batch_rhs(f, u_max):
    """The vectorised ``rhs(X, U, W, theta)`` of a user's f(t, x, u, w): one call per run, σ(u) applied.

    The batch engine passes no time; f is called at t = 0 (time-invariant plants only).
    """

    def rhs(X, U, W, theta):
        Us = clip(U, u_max)
        return np.array([f(0.0, tuple(x), tuple(u), tuple(w)) for x, u, w in zip(X, Us, W)], dtype=float)

    return rhs


def linear_rhs(A, B, u_max, D=None):
    """The vectorised ``rhs(X, U, W, theta)`` of ẋ = Ax + Bσ(u) (+ Dw), |σ(u)_j| ≤ u_max."""

    def rhs(X, U, W, theta):
        dX = X @ A.T + clip(U, u_max) @ B.T
        return dX if D is None else dX + W @ D.T

    return rhs


def et_model(case, params: Mapping[str, Any], design: Design, *, B=B_ET, D=D_ET, rhs=None) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the law (68) vectorised.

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

    return numpy_batch.BatchModel(
        name=case.name,
        x0=np.asarray(params["x0"], float),
        R=R,
        starts=starts,
        b=case.polytope(params).b,
        u_max=np.array([u_max]),
        D=D,
        w_max=params["w_max"],
        rhs=section54 if rhs is None else rhs,
        controller=law,
        dt=params["dt"],
        t_final=params["t_final"],
        h_min=params["h_min"],
        setting=dict(params),
    )
