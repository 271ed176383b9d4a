"""The falsification hooks of the cases of your own plant (:func:`ccbook.cases.custom.from_matrices`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._hooks import certified_model, ism_law
from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel

__all__ = ["linear_ism_model"]


def linear_ism_model(case, setting: Mapping[str, Any], design: Design, *, D, C) -> BatchModel:
    """The falsification hook of an ISM design of ẋ = Ax + Bσ(u) + Dw (or f), ẋ_r = r − Cx.

    The plant is the case's own (:meth:`plant`: the extended linear plant of (12), or the reader's f).
    """
    D_z = np.vstack([D, np.zeros((C.shape[0], D.shape[1]))])
    law = ism_law(case, setting, design)
    plant = case.plant(setting)
    return certified_model(case, setting, design, plants=(plant,), law=law, D=D_z, w_max=setting["w_bar"])
