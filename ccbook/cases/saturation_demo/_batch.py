"""The falsification hook of case ``saturation-demo``: ℰ(R) and the loop ẋ = Ax + Bσ(Kx)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._hooks import certified_model
from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel
from ccbook.sim._controllers import SaturatedLinear

__all__ = ["saturation_model"]


def saturation_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The falsification hook: ℰ(R) and the loop ẋ = Ax + Bσ(Kx) (or the reader's f), no w."""
    u_max, n = setting["u_max"], design.matrices["R"].shape[0]
    K = design.matrices["K"]
    return certified_model(
        case,
        setting,
        design,
        plants=(case.plant(setting),),
        law=lambda step: SaturatedLinear(K, u_max),
        D=np.zeros((n, 0)),
        w_max=0.0,
        x0="x0",
    )
