"""The falsification hooks of the cases of your own plant (:func:`ccbook.cases.custom.from_matrices`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.hooks import batch_rhs, certified_model, ism_law, linear_rhs
from ccbook.lmi.record import Design
from ccbook.sim.batch import BatchModel

__all__ = ["linear_ism_model"]


def linear_ism_model(case, setting: Mapping[str, Any], design: Design, *, A, B, C, D, f=None) -> BatchModel:
    """The falsification hook of an ISM design of ẋ = Ax + Bσ(u) + Dw (or f), ẋ_r = r − Cx."""
    r, n = setting["r"], A.shape[0]
    plant = batch_rhs(f, setting["u_max"]) if f is not None else linear_rhs(A, B, setting["u_max"], D)

    def rhs(Z, U, W, theta):
        return np.hstack([plant(Z[:, :n], U, W, theta), r - Z[:, :n] @ C.T])

    D_z = np.vstack([D, np.zeros((C.shape[0], D.shape[1]))])
    law = ism_law(case, setting, design)
    return certified_model(case, setting, design, D=D_z, w_max=setting["w_bar"], rhs=rhs, controller=law)
