"""The falsification hook of case ``saturation-demo``: ℰ(R) and the loop ẋ = Ax + Bσ(Kx), vectorised."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.hooks import batch_rhs, certified_model, linear_rhs
from ccbook.lmi.record import Design
from ccbook.sim.batch import BatchModel, clip

__all__ = ["saturation_model", "BatchSaturated"]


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


def saturation_model(case, setting: Mapping[str, Any], design: Design, *, A, B, f=None) -> BatchModel:
    """The falsification hook: ℰ(R) and the loop ẋ = Ax + Bσ(Kx) (or f), vectorised (no w)."""
    u_max = setting["u_max"]
    return certified_model(
        case,
        setting,
        design,
        x0="x0",
        D=np.zeros((A.shape[0], 0)),
        w_max=0.0,
        rhs=linear_rhs(A, B, u_max) if f is None else batch_rhs(f, u_max),
        controller=lambda runs, step: BatchSaturated(design.matrices["K"], u_max),
    )
