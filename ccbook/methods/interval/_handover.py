"""The hand-over of the switched law (36): the MPC phase brings the predictor into ℛ, checked exactly.

The controller measures nothing, so the predictor sequence ẑ_0, ẑ_1, … it computes does not depend on
the true state or on the disturbance: it is fixed by ẑ_0 = (x̲_0, x̄_0), the design and the MPC. The
MPC phase can therefore be checked exactly, sample by sample, before any simulation: the controller
itself is stepped at t_k = kh (with no state) until ẑ_k enters ℛ, and at every MPC sample the interval
and its motion over (t_k, t_k + h] must stay in 𝒳 (the bound of
:class:`ccbook.methods.interval._intersample.InterSample`); the applied input is clipped to |u| ≤ u_max by the
controller. From the entry sample on, the design's own checks (invariance of ℛ, ℛ in 𝒳 between samples,
|û| ≤ u_max on ℛ) take over.

What this certifies, for every x(0) ∈ [x̲_0, x̄_0] and every w with w̲ ≤ w ≤ w̄ (Assumption 4): x(t)
stays in its predicted interval, the interval stays in 𝒳 at every t ≥ 0 and |u| ≤ u_max. What it does
not: optimality of the MPC, or any other ẑ_0 — each z0 is checked on its own.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi._record import Check
from ccbook.methods.interval._intersample import InterSample

__all__ = ["handover_checks", "with_handover"]


def handover_checks(law, faces, max_steps: int = 400) -> tuple[dict, dict]:
    """Step a switched :class:`IntervalPredictorController` from ẑ_0 to the entry into ℛ; the checks.

    Parameters
    ----------
    law : IntervalPredictorController
        In mode ``"switched"``; it is reset before and after.
    faces : ndarray, shape (k, 2n)
        Interval faces of 𝒳.
    max_steps : int
        Most samples before the entry into ℛ (the check fails beyond).

    Returns
    -------
    checks : dict of str → Check
        ``handover_reached`` (ẑ_k ∈ ℛ within ``max_steps`` samples) and ``mpc_phase_in_constraints``.
    facts : dict of str → float
        ``mpc_phase_samples``; ``handover_time`` [s] when reached, ``mpc_phase_peak`` when there is a phase.
    """
    if law.mode != "switched":
        raise InvalidInput("law", law.mode, "must be a switched controller (36)")
    if int(max_steps) != max_steps or max_steps < 1:
        raise InvalidInput("max_steps", max_steps, "must be an integer ≥ 1")
    sampled = law.sampled
    zero = tuple(0.0 for _ in range(sampled.n))
    bound = InterSample(sampled, faces)
    law.reset()
    entry = None
    peak = -np.inf
    for k in range(int(max_steps) + 1):
        law(k * sampled.h, zero)
        if law.log["mode"][-1] == 1.0:
            entry = k
            break
        peak = max(peak, float(np.max(bound.peak(law.log["z"][-1], law.log["u"][-1]))))
    law.reset()
    samples = max_steps if entry is None else entry
    reached = entry is not None
    t_in = None if entry is None else entry * sampled.h
    checks = {
        "handover_reached": Check(
            "handover_reached",
            reached,
            t_in,
            f"the switched law's predictor, from ẑ_0, enters ℛ within {max_steps} samples (value: time [s])",
        ),
        "mpc_phase_in_constraints": Check(
            "mpc_phase_in_constraints",
            reached and peak <= 1.0,
            peak if reached and samples else None,
            "at every MPC sample before the entry, max over t ∈ [t_k, t_k + h] of r_i z(t) ≤ 1",
        ),
    }
    facts = {"mpc_phase_samples": samples}
    if reached:
        facts["handover_time"] = t_in
    if reached and samples:
        facts["mpc_phase_peak"] = peak
    return checks, facts


def with_handover(design, law, faces, *, max_steps: int = 400):
    """``design`` with the checks and facts of :func:`handover_checks` added (and z0 in its params)."""
    checks, facts = handover_checks(law, faces, max_steps)
    return replace(
        design,
        checks={**design.checks, **checks},
        scalars={**design.scalars, **facts},
        params={**design.params, "z0": tuple(float(v) for v in law.z0)},
    )
