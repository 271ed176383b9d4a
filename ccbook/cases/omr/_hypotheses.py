"""The hypotheses of the OMR design that involve several axes (chapter 6, (93)).

``coriolis_bound``: the xy design's perturbation bound contains k·v_c·ω_c, the Coriolis part of w̃
in (93) for |q̇| ≤ v_c, |θ̇| ≤ ω_c, with k the coefficient of the reading ``coriolis`` (2·a2 of (90)
or a2 of (91)); its detail names the equation followed. It holds on the certified sets when the
largest |q̇| over ℰ(R_xy) and the largest |θ̇| over ℰ(R_θ) respect those bounds (see
:mod:`ccbook.cases.omr`).
``perturbation_bound``: the applied w1, w2, w3 respect the design bounds (Assumption 8).
``applied_law``: the simulated law is the discontinuous (18) the certificate covers (the continuous
(25) is solved, not certified; :func:`ccbook.methods.ism._hypotheses.applied_law`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi._record import Check, Design
from ccbook.methods.ism._decoupled import coordinate_bound
from ccbook.methods.ism._hypotheses import applied_law
from ccbook.sim.plants._omr import OmrModel
from ccbook.sim.plants._omr_signals import OmrPerturbation
from ccbook.thesis import ch6

__all__ = ["coupling_checks"]

_READING = {"eq90": "2·a2, as (90) prints C(ξ̇)", "eq91": "a2, as f of (91a) and (93)"}


def coupling_checks(
    model: OmrModel, setting: Mapping[str, Any], designs: Mapping[str, Design]
) -> dict[str, Check]:
    """The hypotheses across axes: the Coriolis bound on the safe sets, and |w_j| ≤ w̄_j."""
    v_cert = coordinate_bound(designs["xy"], 1)
    omega_cert = coordinate_bound(designs["theta"], 1)
    reading = setting["coriolis"]
    coef = model.coriolis_coefficient(reading)
    needed = model.coriolis_bound(v_cert, omega_cert, reading)
    assumed = model.coriolis_bound(setting["v_c"], setting["omega_c"], reading)
    label = _READING[reading]
    applied = OmrPerturbation(ch6.PERTURBATION.values(), setting["w_scale"]).bounds()
    bound = np.array([setting["w_bar_xy"], setting["w_bar_xy"], setting["w_bar_theta"]])
    peaks = [(designs[g].checks["(20)"].value, setting[f"alpha_{g}"]) for g in ("xy", "theta")]
    peak, alpha = max(peaks, key=lambda pa: pa[0] / pa[1])
    return {
        "applied_law": applied_law(
            setting["controller"], chapter=3, peak=peak, margin=alpha, width=setting["tau"]
        ),
        "coriolis_bound": Check(
            "coriolis_bound",
            needed <= assumed * (1 + 1e-9),
            needed,
            f"k·max|q̇|·max|θ̇| over ℰ(R_xy), ℰ(R_θ) = {coef:.4g}·{v_cert:.4g}·{omega_cert:.4g} ≤ "
            f"k·v_c·ω_c = {assumed:.4g}, the Coriolis part of w̄_xy; k = {label}",
        ),
        "perturbation_bound": Check(
            "perturbation_bound",
            bool(np.all(applied <= bound * (1 + 1e-12))),
            float(np.max(applied - bound)),
            "sup|w_j(t)| − w̄_j ≤ 0 for the applied w1, w2, w3 (Assumption 8)",
        ),
    }
