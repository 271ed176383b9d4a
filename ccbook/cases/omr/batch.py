"""The falsification hook of case ``omr``: the certified OMR loop as a :class:`~ccbook.sim.batch.BatchModel`.

The certified set is a **product** ℰ(R_xy) × ℰ(R_xy) × ℰ(R_θ) (one safe set per axis), so the
model's level is the largest of the three levels z_jᵀR_j z_j, not the level of a block-diagonal R
(:class:`ProductModel`). The references r_j(t) are time-varying and the harness's right-hand side has
no time argument, so the batch state carries the clock as a tenth column (ṫ = 1, no face, no level).
The external perturbations act at their design bounds |w_j| ≤ w̄_j (``D`` holds w̄_j/M_j, ``w_max`` = 1);
the Coriolis coupling is in the right-hand side, as in :class:`~ccbook.sim.omr.OmrPlant`; the damping
uncertainty takes its extremes ±δ_I.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.linalg import block_diag

from ccbook.lmi.record import Design
from ccbook.methods.ism.batch import BatchIsm
from ccbook.methods.ism.decoupled import part
from ccbook.sim.batch import BatchModel, clip, ellipsoid_boundary

__all__ = ["ProductModel", "BatchDecoupled", "omr_model"]

_BLOCKS = (slice(0, 3), slice(3, 6), slice(6, 9))
_GROUPS = ("xy", "xy", "theta")


@dataclass(frozen=True)
class ProductModel(BatchModel):
    """A :class:`BatchModel` whose certified set is a product of ellipsoids ℰ(R_j) on state blocks."""

    blocks: tuple = ()

    def level(self, X: np.ndarray) -> np.ndarray:
        """max_j z_jᵀ R_j z_j per row of X (≤ 1 exactly when every block is in its ellipsoid)."""
        out = np.full(X.shape[0], -np.inf)
        for block in self.blocks:
            Z = X[:, block]
            np.maximum(out, np.einsum("ij,ij->i", Z @ self.R[block, block], Z), out=out)
        return out


class BatchDecoupled:
    """Three vectorised laws (14) on the state blocks; the ISM integrals follow the caller's step.

    The harness repeats runs at dt/2 and dt/4; the integral of (16) must use the step actually taken,
    so each call sets the laws' ``dt`` to the time elapsed since the previous call.
    """

    updated = None

    def __init__(self, laws, dt: float):
        self.laws, self.dt = tuple(laws), float(dt)

    def reset(self, X0) -> None:
        """Reset each law on its block; the next step is taken as ``dt``."""
        for law, block in zip(self.laws, _BLOCKS):
            law.reset(X0[:, block])
        self._last = None

    def __call__(self, t, X):
        """U of shape (runs, 3)."""
        step = self.dt if self._last is None or t <= self._last else t - self._last
        self._last = t
        out = []
        for law, block in zip(self.laws, _BLOCKS):
            law.dt = step
            out.append(law(t, X[:, block]))
        return np.hstack(out)


def _product_boundary(Rs, rng, count: int) -> np.ndarray:
    """Points of the product set with at least one block on its boundary (the others inside)."""
    out = np.zeros((count, 10))
    full = rng.integers(0, 3, count)
    for j, (block, R) in enumerate(zip(_BLOCKS, Rs)):
        scale = np.where(full == j, 1.0, rng.uniform(0.0, 1.0, count) ** (1 / 3))
        out[:, block] = ellipsoid_boundary(R, rng, count) * scale[:, None]
    return out


def omr_model(case, setting: Mapping[str, Any], design: Design) -> ProductModel:
    """The hook of the falsification harness for case ``omr`` (module notes)."""
    model, refs = case.model, case.references(setting)
    mode = setting["controller"] if setting["controller"].startswith("ism") else "ism"
    dt = setting["dt"]
    laws = []
    for group in _GROUPS:
        d = case.designer(setting, group, design.form)
        gain = d.gain(part(design, group))
        laws.append(
            dict(
                K=design.matrices[f"K_{group}"], G=d.G, Abar=d.Abar, Bbar=d.Bbar, F=d.F, gain=gain,
                u0max=design.scalars[f"u0max_{group}"],
            )
        )  # fmt: skip
    tau = np.array([setting["tau_max_xy"], setting["tau_max_xy"], setting["tau_max_theta"]])
    w_bar = np.array([setting["w_bar_xy"], setting["w_bar_xy"], setting["w_bar_theta"]])
    inv_m = np.array([1 / model.M1, 1 / model.M2, 1 / model.M3])
    damping = np.array([model.c_xy, model.c_xy, model.c_theta])
    D = np.zeros((10, 3))
    D[[1, 4, 7], [0, 1, 2]] = w_bar * inv_m

    def rhs(X, U, W, theta):
        t, out = X[:, 9], np.empty_like(X)
        vel = X[:, [1, 4, 7]]
        acc = -damping * (1 + theta[:, :1]) * vel + (clip(U, tau) + w_bar * W) * inv_m
        acc[:, 0] -= model.a2 * inv_m[0] * X[:, 7] * X[:, 4]
        acc[:, 1] += model.a2 * inv_m[1] * X[:, 7] * X[:, 1]
        for j, ref in enumerate(refs):
            out[:, 3 * j] = vel[:, j]
            out[:, 3 * j + 1] = acc[:, j]
            out[:, 3 * j + 2] = ref.values(t) - X[:, 3 * j]
        out[:, 9] = 1.0
        return out

    def law(runs, step):
        return BatchDecoupled(
            [BatchIsm(v["K"], v["G"], v["Abar"], Bbar=v["Bbar"], F=v["F"], r=0.0, u0max=v["u0max"],
                      gain=v["gain"], dt=step, mode=mode, tau=setting["tau"]) for v in laws],
            step,
        )  # fmt: skip

    Rs = [design.matrices[f"R_{g}"] for g in _GROUPS]
    b = case.constraints(setting).b
    px, py, pt = setting["z0"]
    return ProductModel(
        name=case.name,
        x0=np.array([px, 0, 0, py, 0, 0, pt, 0, 0, 0.0]),
        R=block_diag(*Rs, np.zeros((1, 1))),
        starts=lambda rng, count: _product_boundary(Rs, rng, count),
        b=np.hstack([b, np.zeros((b.shape[0], 1))]),
        u_max=tau,
        D=D,
        w_max=1.0,
        rhs=rhs,
        controller=law,
        thetas=((-setting["delta_I"],), (setting["delta_I"],)),
        dt=dt,
        t_final=setting["t_final"],
        setting=dict(setting),
        blocks=_BLOCKS,
    )
