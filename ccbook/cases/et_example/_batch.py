"""The falsification hook of case ``et-example``: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the law (68)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._hooks import certified_model
from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel
from ccbook.methods.sampled._trigger import erosion_boundary

__all__ = ["et_model"]


def et_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The falsification hook: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the case's plant and its law (68).

    The plant is the case's own (:meth:`plant`: the section 5.4 plant, or the linear plant or the
    reader's f of :func:`ccbook.cases.custom.from_matrices`), the law its ``switched`` controller; w
    enters through the chain's D with |w| ≤ w_max, and two updates must stay h_min apart.
    """
    R = design.matrices["R"]
    radius = design.scalars["varepsilon"] if design.form == "valid" else design.scalars["varepsilon"] ** 0.5
    edge = erosion_boundary(R, radius, 720)

    def starts(rng, count):
        pool = edge if len(edge) else np.asarray(setting["x0"], float)[None, :]
        return pool[rng.integers(0, len(pool), count)]

    def law(step):
        return case.controller(design, setting, "switched")

    model = certified_model(
        case,
        setting,
        design,
        plants=(case.plant(setting),),
        law=law,
        D=case.chain_plant.D,
        w_max=setting["w_max"],
        x0="x0",
        h_min=setting["h_min"],
    )
    return dataclasses.replace(model, starts=starts)
