"""The falsification hook of case ``pendulum``: ℰ(R), the vectorised pendulum (26) and the law (14)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.hooks import certified_model, ism_law
from ccbook.lmi.record import Design
from ccbook.sim.batch import BatchModel, clip

__all__ = ["pendulum_model"]


def pendulum_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R), the vectorised pendulum (26) and the law (14).

    The uncertain δ_p takes its extremes ±δ̄ (δ̄ = |delta_p|, the design bound); w enters through D
    with |w| ≤ w̄. The law is ``setting["controller"]`` when it is an ISM law, else ``"ism"``.
    """
    plant = case.plant(setting)
    r, J, c, u_max = setting["r"], plant.J, plant.c, setting["u_max"]
    d1, d2 = plant.d1, plant.d2

    def rhs(Z, U, W, theta):
        x1, w, out = Z[:, 0], W[:, 0], np.empty_like(Z)
        out[:, 0] = Z[:, 1] + d1 * w if d1 else Z[:, 1]
        out[:, 1] = clip(U[:, 0], u_max) / J - (c + theta[:, 0]) * np.sin(x1) + d2 * w
        out[:, 2] = r - x1
        return out

    dbar = abs(setting["delta_p"])
    return certified_model(
        case,
        setting,
        design,
        D=np.array([[d1], [d2], [0.0]]),
        w_max=setting["w_bar"],
        rhs=rhs,
        controller=ism_law(case, setting, design),
        thetas=((-dbar,), (dbar,)),
    )
