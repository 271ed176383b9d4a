"""The falsification hook of case ``pendulum``: ℰ(R), the pendulum (26) at ±δ̄ and the law (14)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._hooks import certified_model, ism_law
from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel

__all__ = ["pendulum_model"]


def pendulum_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The falsification hook: ℰ(R), the pendulum (26) and the law (14).

    The uncertain δ_p takes its extremes ±δ̄ (δ̄ = |delta_p|, the design bound: one plant each); w
    enters through D with |w| ≤ w̄. The law is ``setting["controller"]`` when it is an ISM law, else
    ``"ism"``.
    """
    dbar = abs(setting["delta_p"])
    plants = tuple(case.plant(dict(setting, delta_p=d)) for d in (-dbar, dbar))
    d1, d2 = plants[0].d1, plants[0].d2
    return certified_model(
        case,
        setting,
        design,
        plants=plants,
        law=ism_law(case, setting, design),
        D=np.array([[d1], [d2], [0.0]]),
        w_max=setting["w_bar"],
        thetas=((-dbar,), (dbar,)),
    )
