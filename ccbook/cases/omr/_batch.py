"""The falsification hook of case ``omr``: its certified loop as a :class:`~ccbook.loops._model.BatchModel`.

The runs step the case's own kernels: the robot (91a) with its references and the Coriolis coupling
(:class:`~ccbook.sim.plants._omr.OmrPlant`) at the extremes ±δ_I of the damping uncertainty, and the
three laws (14) as one (:class:`~ccbook.sim._decoupled.Decoupled`). The certified set is a **product**
ℰ(R_xy) × ℰ(R_xy) × ℰ(R_θ) (one safe set per axis), so the monitor's level is the largest of the three
levels z_jᵀR_j z_j, not the level of a block-diagonal R (:class:`ProductMonitor`). The external
perturbations act at their design bounds |w_j| ≤ w̄_j.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel, ellipsoid_boundary
from ccbook.loops._monitors import block_face, block_level, ellipsoid_input, nested
from ccbook.methods.ism._law import IsmController
from ccbook.sim._decoupled import Decoupled
from ccbook.sim._kernels import kernel
from ccbook.sim.plants._omr import AXES

__all__ = ["ProductMonitor", "product_monitor", "omr_model"]

_GROUPS = ("xy", "xy", "theta")


@kernel
def product_checks(mon, t, x, sig, out):
    """The level max_j z_jᵀR_j z_j and the largest face max_j,i F_j,i z_j over the blocks z_j of x."""
    R, F = mon.R, mon.faces
    size = len(R[0])
    level, face = -np.inf, -np.inf
    for j in range(len(R)):
        level = max(level, block_level(R[j], x, j * size))
        face = max(face, block_face(F[j], x, j * size))
    out[0] = level
    out[1] = face


@kernel
def product_greedy(mon, t, x, sig, g):
    """g_j = sign(z_jᵀ R_j d_j): the sign of w_j that raises the level of its block z_j fastest."""
    size = len(mon.R[0])
    for j in range(len(mon.RD)):
        o, RD = j * size, mon.RD[j]
        acc = 0.0
        for a in range(size):
            acc += x[o + a] * RD[a]
        g[j] = 1.0 if acc > 0 else (-1.0 if acc < 0 else 0.0)


class ProductMonitor(NamedTuple):
    """ℰ(R_1) × … × ℰ(R_m) and the faces F_j z_j ≤ 1 on consecutive blocks z_j, |u_i| ≤ u_max,i.

    R_j (r, r), F_j (k, r), u_max (p,) and R_j d_j (r,), where d_j is how w_j enters block j (w_j
    enters no other block), as tuples of floats: a compiled call reads them without reference
    counting (arrays in its arguments cost an atomic increment and decrement each).
    """

    R: tuple
    faces: tuple
    u_max: tuple
    RD: tuple
    checks = product_checks
    input = ellipsoid_input
    greedy = product_greedy


def product_monitor(Rs, faces, u_max, ds) -> ProductMonitor:
    """The monitor of the product of ℰ(R_j) (each (r, r)) inside the faces F_j (k, r) of each block.

    ``u_max`` (p,) bounds the input; w_j enters block j along ``ds[j]`` (r,).
    """
    RD = [np.asarray(R, dtype=float) @ np.asarray(d, dtype=float) for R, d in zip(Rs, ds)]
    return ProductMonitor(nested(Rs), nested(faces), nested(np.atleast_1d(u_max)), nested(RD))


def _product_boundary(Rs, rng, count: int) -> np.ndarray:
    """Points of the product set with at least one block on its boundary (the others inside)."""
    size = Rs[0].shape[0]
    out = np.zeros((count, size * len(Rs)))
    full = rng.integers(0, len(Rs), count)
    for j, R in enumerate(Rs):
        scale = np.where(full == j, 1.0, rng.uniform(0.0, 1.0, count) ** (1 / size))
        out[:, j * size : (j + 1) * size] = ellipsoid_boundary(R, rng, count) * scale[:, None]
    return out


def _law(case, design: Design, setting, mode: str, step: float) -> Decoupled:
    """The case's three laws (14), their integrals of (16) accumulated with ``step`` (dt/16 too)."""
    laws = [IsmController(**dict(case.law_arguments(design, setting, mode, axis), dt=step)) for axis in AXES]
    return Decoupled(laws, (3, 3, 3), AXES)


def omr_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of the falsification harness for case ``omr`` (module notes).

    The law is ``setting["controller"]`` when it is an ISM law, else ``"ism"``; w = w̄ ⊙ s, |s_j| ≤ 1,
    enters the velocity rows through 1/M_j.
    """
    mode = setting["controller"] if setting["controller"].startswith("ism") else "ism"
    delta = setting["delta_I"]
    plants = tuple(case.plant(dict(setting, delta_I=d)) for d in (-delta, delta))
    tau = np.array([setting["tau_max_xy"], setting["tau_max_xy"], setting["tau_max_theta"]])
    w_bar = np.array([setting["w_bar_xy"], setting["w_bar_xy"], setting["w_bar_theta"]])
    ds = [(0.0, 1.0 / m, 0.0) for m in (case.model.M1, case.model.M2, case.model.M3)]  # w_j: ẍ_j's row
    Rs = [design.matrices[f"R_{g}"] for g in _GROUPS]
    b = case.constraints(setting).b
    return BatchModel(
        name=case.name,
        x0=np.asarray(case.initial_state(setting), dtype=float),
        starts=lambda rng, count: _product_boundary(Rs, rng, count),
        b=b,
        plants=plants,
        thetas=((-delta,), (delta,)),
        law=lambda step: _law(case, design, setting, mode, step),
        monitor=product_monitor(Rs, [case.polytope(setting, g).b for g in _GROUPS], tau, ds),
        w_bound=w_bar,
        dt=setting["dt"],
        t_final=setting["t_final"],
        setting=dict(setting),
    )
