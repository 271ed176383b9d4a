"""Checkers of notebook 07 (chapter 7: unicycle tracking with the unit-vector ISM, ``umr-lemniscate``).

All use the ``umr-lemniscate`` case at its defaults unless ``setting`` overrides them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.sim._unicycle import Lemniscate
from ccbook.studies._feasibility import attempt, certified_at, design_at
from ccbook.teaching.exercises._feedback import Feedback, number_in, vector_of

__all__ = ["largest_share", "certified_start", "largest_dmax"]


def _case(setting: Mapping[str, Any] | None):
    case = get_case("umr-lemniscate")
    return case, case.parse(dict(setting or {}))


@setting_keyword
def largest_share(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 7.1: the largest share s ∈ [0.01, 0.99] of τ̄ᵢ for u₀ (both channels) to within 0.01.

    Property: the design with ``u0_share = (s, s)`` is certified and the one at s + 0.01 is not.
    """
    number = number_in("7.1", value, 0.01, 0.99, "the share s")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    here = certified_at(case, {**base, "u0_share": (number, number)})
    beyond = certified_at(case, {**base, "u0_share": (number + 0.01, number + 0.01)})
    if here and not beyond:
        return Feedback("7.1", True, f"certified at s = {number:.3f}, not at {number + 0.01:.3f}")
    if not here:
        return Feedback("7.1", False, f"not certified at s = {number:.3f}: the largest share is smaller")
    return Feedback("7.1", False, f"still certified at s = {number + 0.01:.3f}: the largest share is larger")


@setting_keyword
def certified_start(pose, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 7.2: a start pose (x, y, θ), |x|, |y| ≤ 3, with e(0) in ℰ(R).

    The pose must differ by at least 10⁻³ (in some entry) from the default start and from the reference's
    pose at t = 0.

    Property: the design at ``pose0 = pose`` passes its check ``e0_in_safe_set``.
    """
    start = vector_of("7.2", pose, 3, "the pose (x, y, θ)")
    if isinstance(start, Feedback):
        return start
    if np.max(np.abs(start[:2])) > 3.0:
        return Feedback("7.2", False, f"x and y must lie in [−3, 3], got {start[:2].tolist()}")
    case, base = _case(setting)
    if np.max(np.abs(start - np.asarray(base["pose0"]))) < 1e-3:
        return Feedback("7.2", False, "that is (within 10⁻³) the default start: choose another one")
    reference = np.asarray(case.reference(base)(0.0)[:3])
    if np.max(np.abs(start - reference)) < 1e-3:
        return Feedback("7.2", False, "that is (within 10⁻³) the reference pose, e(0) ≈ 0: choose another")
    design, error = attempt(case, {**base, "pose0": tuple(start)})
    if design is None:
        return Feedback("7.2", False, f"no design: {error}")
    check = design.checks["e0_in_safe_set"]
    if check.passed:
        return Feedback("7.2", True, f"e(0)ᵀRe(0) = {check.value:.3g} ≤ 1: the start is certified")
    return Feedback("7.2", False, f"e(0)ᵀRe(0) = {check.value:.3g} > 1: e(0) lies outside ℰ(R)")


def _exists(case, base, d_max: float) -> bool:
    return design_at(case, {**base, "d_max": d_max}) is not None


@setting_keyword
def largest_dmax(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 7.3 (pen and paper): the largest d_max ∈ [0, 0.5] with a design, to within 0.005.

    The derivation sets r_e = ((1 − s)τ̄₂ − κ − d_max√(v_max² + ω_max²))/((1 + d_max)ω_max) to 0; the
    checker instead solves the design at d_max − 0.005 (a design) and d_max + 0.005 (none).
    """
    number = number_in("7.3", value, 0.0, 0.5, "d_max")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    below, above = _exists(case, base, max(number - 0.005, 0.0)), _exists(case, base, number + 0.005)
    if below and not above:
        return Feedback(
            "7.3", True, f"a design at d_max = {number - 0.005:.4f}, none at {number + 0.005:.4f}"
        )
    if abs(number - _no_share(case, base)) <= 0.005:
        return Feedback("7.3", False, f"{number:.4f} spends all of τ̄₂ on u_I: only (1 − s)τ̄₂ is left for it")
    if above:
        return Feedback("7.3", False, f"a design still exists at {number + 0.005:.4f}: d_max is larger")
    return Feedback("7.3", False, f"no design even at {max(number - 0.005, 0):.4f}: d_max is smaller")


def _no_share(case, base) -> float:
    """The typical mistake: the d_max of the budget without the share s of τ̄₂ given to u₀."""
    tau2 = base["v_max"] - Lemniscate(base["omega0"]).bounds()["v_max"]
    return (tau2 - base["kappa"]) / math.hypot(base["v_max"], base["omega_max"])
