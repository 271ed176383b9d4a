"""Checkers of notebook 08 (chapter 8: unicycle tracking with the event-triggered law, ``umr-et``).

All use the ``umr-et`` case at its defaults unless ``setting`` overrides them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.sim._unicycle import Lemniscate
from ccbook.studies._feasibility import attempt, certified_at
from ccbook.teaching.exercises._feedback import Feedback, number_in, vector_of

__all__ = ["largest_h_min", "wheel_safe", "speed_budget"]


@setting_keyword
def largest_h_min(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 8.1: the largest h_min ∈ [10⁻⁴, 0.01] s (to within 5 %) with a certified design.

    Property: certified at h_min = value, and at 1.05·value the check ``saturated_hold_covered`` fails
    (a failure of Lemma 8 (72) alone, a local numerical gap near 1.1 ms, is not that boundary).
    """
    number = number_in("8.1", value, 1e-4, 0.01, "h_min")
    if isinstance(number, Feedback):
        return number
    case = get_case("umr-et")
    base = case.parse(dict(setting or {}))
    if not certified_at(case, {**base, "h_min": number}):
        return Feedback("8.1", False, f"not certified at h_min = {number:g} s: the largest h_min is smaller")
    design, error = attempt(case, {**base, "h_min": 1.05 * number})
    beyond = [str(error)] if design is None else design.failures()
    if not beyond:
        return Feedback("8.1", False, f"still certified at 1.05·h_min = {1.05 * number:g} s: it is larger")
    if "saturated_hold_covered" not in beyond:
        return Feedback(
            "8.1",
            False,
            f"at 1.05·h_min only {', '.join(beyond)} fails: the saturated hold still holds, search higher",
        )
    return Feedback(
        "8.1", True, f"certified at {number:g} s; at {1.05 * number:g} s the saturated hold fails"
    )


def _lap(omega0: float) -> dict:
    return Lemniscate(omega0).sample(np.linspace(0.0, 2 * np.pi / omega0, 4001))


def wheel_safe(tau, *, omega0: float = 0.15, v_max: float = 0.7, omega_max: float = 3.0) -> Feedback:
    """Exercise 8.2: the largest τ limits (τ1, τ2) ≥ 0 (each to 1 %) that keep the wheels in their limits.

    Property: |ω_d| + τ1 ≤ ω_max and v_d + τ2 ≤ v_max on 4001 points of the lap at ``omega0``, and
    1.01·τ1 or 1.01·τ2 breaks it.
    """
    pair = vector_of("8.2", tau, 2, "(τ1, τ2)")
    if isinstance(pair, Feedback):
        return pair
    t1, t2 = (float(v) for v in pair)
    if min(t1, t2) <= 0 or max(t1, t2) > 10:
        return Feedback("8.2", False, f"τ1, τ2 must lie in (0, 10], got ({t1:g}, {t2:g})")
    lap = _lap(omega0)
    w_top, v_top = float(np.max(np.abs(lap["omega"]))), float(np.max(lap["v"]))
    if w_top + t1 > omega_max or v_top + t2 > v_max:
        return Feedback(
            "8.2",
            False,
            f"the wheels exceed their limits: max|ω_d| + τ1 = {w_top + t1:.4f} (≤ "
            f"{omega_max:g}), max v_d + τ2 = {v_top + t2:.4f} (≤ {v_max:g})",
        )
    if w_top + 1.01 * t1 <= omega_max or v_top + 1.01 * t2 <= v_max:
        return Feedback("8.2", False, "safe, but 1 % more of τ1 or τ2 is still safe: they can be larger")
    return Feedback("8.2", True, f"wheel-safe and tight: ({t1:.4f}, {t2:.4f})")


def speed_budget(value, *, omega0: float = 0.25, v_max: float = 0.7) -> Feedback:
    """Exercise 8.3 (pen and paper): τ̄₂ = v_max − v̄_d for the lemniscate at ω0 = 0.25, to 0.1 %.

    The derivation gives v̄_d = √5·ω0 (at ω0t = π/2); the checker takes max v_d over 4001 points of the lap.
    """
    number = number_in("8.3", value, -10.0, 10.0, "τ̄₂")
    if isinstance(number, Feedback):
        return number
    right = v_max - float(np.max(_lap(omega0)["v"]))
    if abs(number - right) <= 1e-3 * abs(right):
        return Feedback("8.3", True, f"{number:.5g} m/s matches v_max − max v_d = {right:.5g} m/s")
    if math.isclose(number, v_max - 2 * omega0, rel_tol=1e-3):
        return Feedback("8.3", False, f"{number:.5g}: v_d = 2ω0 only at t = 0; it is larger at ω0t = π/2")
    if number > v_max:
        return Feedback(
            "8.3", False, f"{number:.5g} > v_max: v̄_d + v_max is the printed budget, it lets |v| exceed v_max"
        )
    return Feedback("8.3", False, f"{number:.5g} differs from v_max − max v_d = {right:.5g} m/s")
