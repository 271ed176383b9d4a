"""The hypotheses of the OMR design that involve several axes (chapter 6, (93)).

``coriolis_bound``: the xy design's perturbation bound contains a2·v_c·ω_c, the Coriolis part of w̃
in (93) for |q̇| ≤ v_c, |θ̇| ≤ ω_c. It holds on the certified sets when the largest |q̇| over ℰ(R_xy)
and the largest |θ̇| over ℰ(R_θ) respect those bounds (see :mod:`ccbook.cases.omr`).
``perturbation_bound``: the applied w1, w2, w3 respect the design bounds (Assumption 8).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi.record import Check, Design
from ccbook.methods.ism.decoupled import coordinate_bound
from ccbook.sim.plants.omr import OmrModel
from ccbook.sim.plants.omr_signals import OmrPerturbation
from ccbook.thesis import ch6

__all__ = ["coupling_checks"]


def coupling_checks(
    model: OmrModel, setting: Mapping[str, Any], designs: Mapping[str, Design]
) -> dict[str, Check]:
    """The hypotheses across axes: the Coriolis bound on the safe sets, and |w_j| ≤ w̄_j."""
    v_cert = coordinate_bound(designs["xy"], 1)
    omega_cert = coordinate_bound(designs["theta"], 1)
    needed = model.coriolis_bound(v_cert, omega_cert)
    assumed = model.coriolis_bound(setting["v_c"], setting["omega_c"])
    applied = OmrPerturbation(ch6.PERTURBATION.values(), setting["w_scale"]).bounds()
    bound = np.array([setting["w_bar_xy"], setting["w_bar_xy"], setting["w_bar_theta"]])
    return {
        "coriolis_bound": Check(
            "coriolis_bound",
            needed <= assumed * (1 + 1e-9),
            needed,
            f"a2·max|q̇|·max|θ̇| over ℰ(R_xy), ℰ(R_θ) = a2·{v_cert:.4g}·{omega_cert:.4g} ≤ "
            f"a2·v_c·ω_c = {assumed:.4g}, the Coriolis part of w̄_xy",
        ),
        "perturbation_bound": Check(
            "perturbation_bound",
            bool(np.all(applied <= bound * (1 + 1e-12))),
            float(np.max(applied - bound)),
            "sup|w_j(t)| − w̄_j ≤ 0 for the applied w1, w2, w3 (Assumption 8)",
        ),
    }
