"""Checkers of notebook 05 (chapter 5: event-triggered and periodic sampled control, ``et-example``).

All use the ``et-example`` case at its defaults (the workbook's nearest feasible setting) unless ``setting``
overrides them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.core.sets import Ellipsoid
from ccbook.studies._feasibility import attempt, certified_at
from ccbook.teaching.exercises._feedback import Feedback, number_in, vector_of

__all__ = ["largest_w_max", "largest_rho", "faster_decay", "disturbance_reach"]

UPDATES = 100


def _case(setting: Mapping[str, Any] | None):
    case = get_case("et-example")
    return case, case.parse(dict(setting or {}))


@setting_keyword
def largest_w_max(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 5.1: the largest w_max ∈ [0.01, 1] (to 1 %) for which the chain (Lemmas 7–9) has a design.

    Property: a design exists at 0.99·value and none at 1.01·value (an inaccurate solver status is
    re-tried, see :func:`ccbook.studies._feasibility.attempt`).
    """
    number = number_in("5.1", value, 0.01, 1.0, "w_max")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    below = certified_at(case, {**base, "w_max": 0.99 * number}, need="feasible", retries=2)
    above = certified_at(case, {**base, "w_max": 1.01 * number}, need="feasible", retries=2)
    if below and not above:
        return Feedback("5.1", True, f"a design at 0.99·{number:.4g}, none at 1.01·{number:.4g}")
    if above:
        return Feedback("5.1", False, f"a design still exists at 1.01·{number:.4g}: the boundary is larger")
    return Feedback("5.1", False, f"no design even at 0.99·{number:.4g}: the boundary is smaller")


def _updates(case, base, design, rho: float) -> tuple[int, float]:
    _, m = case.simulate(case.parse({**base, "rho": rho}), "event", design)
    return int(m["updates"]), float(m["max_safe_level"])


@setting_keyword
def largest_rho(value, *, design=None, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 5.2: the largest ρ ∈ [0.2, 1.5] (to 5 %) with at most 100 updates of the event law in 10 s.

    Property: the run of controller ``"event"`` from x(0) with ρ = value stays in ℰ(R) and sends at most
    100 updates, and with 1.05·value it sends more. ``design`` is the default design (solved if not given).
    """
    number = number_in("5.2", value, 0.2, 1.5, "ρ")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    design = design if design is not None else case.design(base)
    here, level = _updates(case, base, design, number)
    if level > 1 + 1e-9:
        return Feedback("5.2", False, f"the run leaves ℰ(R) (level {level:.4f}) at ρ = {number:g}")
    if here > UPDATES:
        return Feedback("5.2", False, f"{here} updates at ρ = {number:g} (> {UPDATES}): ρ must be smaller")
    beyond, _ = _updates(case, base, design, 1.05 * number)
    if beyond <= UPDATES:
        return Feedback("5.2", False, f"still {beyond} updates at 1.05·ρ: the largest ρ is larger")
    return Feedback("5.2", True, f"{here} updates at ρ = {number:g}, {beyond} at 1.05·ρ")


@setting_keyword
def faster_decay(answer, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 5.3: (κ2, γ3), κ2 ∈ [0.4, 1], γ3 ∈ [0.5, 20], for which Algorithm 5.2 gives h̄ ≥ 0.16 s.

    Property: the chain's design at these values has ``h_bar`` ≥ 0.16 and its independent
    exact-discretisation check ``sampled_check`` passes.
    """
    pair = vector_of("5.3", answer, 2, "(κ2, γ3)")
    if isinstance(pair, Feedback):
        return pair
    kappa2, gamma3 = (float(v) for v in pair)
    if not (0.4 <= kappa2 <= 1.0 and 0.5 <= gamma3 <= 20.0):
        return Feedback(
            "5.3", False, f"need κ2 in [0.4, 1] and γ3 in [0.5, 20], got ({kappa2:g}, {gamma3:g})"
        )
    case, base = _case(setting)
    design, error = attempt(case, {**base, "kappa2": kappa2, "gamma3": gamma3})
    if design is None:
        return Feedback("5.3", False, f"no design: {error}")
    h_bar = design.scalars["h_bar"]
    if not design.checks["sampled_check"].passed:
        return Feedback("5.3", False, f"h̄ = {h_bar:.4f} s, but the exact-discretisation check fails")
    if h_bar < 0.16:
        return Feedback("5.3", False, f"h̄ = {h_bar:.4f} s < 0.16 s: try another γ3")
    return Feedback("5.3", True, f"h̄ = {h_bar:.4f} s ≥ 0.16 s at κ2 = {kappa2:g}, and the check passes")


@setting_keyword
def disturbance_reach(value, *, design=None, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 5.4 (pen and paper): max (x₁ + x₂) = max Dᵀx over ℰ(R) of the default design, to 0.1 %.

    The derivation gives √(DᵀR⁻¹D) (the support function of ℰ(R) in the direction D = (1, 1)); the
    checker takes the largest x₁ + x₂ over 20 000 boundary points of ℰ(R), independent of that formula.
    """
    number = number_in("5.4", value, 0.0, 100.0, "max (x₁ + x₂)")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    design = design if design is not None else case.design(base)
    R = np.asarray(design.matrices["R"], dtype=float)
    sampled = float(Ellipsoid(R).boundary(20_000).sum(axis=1).max())
    if abs(number - sampled) <= 1e-3 * sampled:
        return Feedback("5.4", True, f"{number:.5g} matches the boundary's largest x₁ + x₂ = {sampled:.5g}")
    ones = np.ones(2)
    if abs(number - np.sqrt(ones @ R @ ones)) <= 1e-3 * sampled:
        return Feedback("5.4", False, f"{number:.5g} = √(DᵀRD): the support function needs R⁻¹, not R")
    return Feedback("5.4", False, f"{number:.5g} differs from the boundary's largest x₁ + x₂ = {sampled:.5g}")
