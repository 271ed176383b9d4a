"""The falsification hook of case ``et-example``: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the law (68)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.hooks import certified_model
from ccbook.lmi.record import Design
from ccbook.methods.sampled.batch import BatchSwitched
from ccbook.methods.sampled.trigger import erosion_boundary
from ccbook.sim.batch import BatchModel
from ccbook.sim.plants import EtExamplePlant

__all__ = ["et_model"]

B_ET, D_ET = EtExamplePlant.B, EtExamplePlant.D


def et_model(case, setting: Mapping[str, Any], design: Design, *, B=B_ET, D=D_ET, rhs=None) -> BatchModel:
    """The hook of :mod:`ccbook.falsification`: ℰ(R), starts on ∂(ℰ(R) − ℰ(R_s)), the law (68) vectorised.

    ``B``, ``D`` and the vectorised ``rhs(X, U, W, theta)`` default to the section 5.4 plant.
    """
    R, u_max = design.matrices["R"], setting["u_max"]
    radius = design.scalars["varepsilon"] if design.form == "valid" else design.scalars["varepsilon"] ** 0.5
    edge = erosion_boundary(R, radius, 720)

    def starts(rng, count):
        pool = edge if len(edge) else np.asarray(setting["x0"], float)[None, :]
        return pool[rng.integers(0, len(pool), count)]

    def section54(X, U, W, theta):
        x1, x2, w = X[:, 0], X[:, 1], W[:, 0]
        return np.column_stack([-x1 + (1.0 + x1) * x2 + w, (2.0 * x1 - 1.0) * x2 + U[:, 0] + w])

    def law(runs, step):
        K, K2, P = (design.matrices[k] for k in ("K", "K2", "P"))
        h = {"h_min": setting["h_min"], "h_bar": design.scalars["h_bar"]}
        return BatchSwitched(K, K2, u_max, R=R, B=B, rho=setting["rho"], P=P, **h)

    return certified_model(
        case,
        setting,
        design,
        x0="x0",
        starts=starts,
        D=D,
        w_max=setting["w_max"],
        rhs=section54 if rhs is None else rhs,
        controller=law,
        h_min=setting["h_min"],
    )
