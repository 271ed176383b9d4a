"""Checkers of notebook 06 (chapter 6: the omnidirectional robot, case ``omr``).

All use the ``omr`` case at its defaults unless ``setting`` overrides them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from scipy.optimize import brentq

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.studies._feasibility import attempt
from ccbook.teaching.exercises._feedback import Feedback, largest_certified, number_in, vector_of

__all__ = ["largest_delta", "largest_amplitude", "fast_robot", "rise_time"]


def _case(setting: Mapping[str, Any] | None):
    case = get_case("omr")
    return case, case.parse(dict(setting or {}))


@setting_keyword
def largest_delta(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 6.1: the largest damping uncertainty δ_I (to 1 %, in (0, 1]) with a certified design."""
    number = number_in("6.1", value, 1e-6, 1.0, "δ_I")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    return largest_certified("6.1", case, base, "delta_I", number, rel=0.01)


@setting_keyword
def largest_amplitude(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 6.2: the largest reference amplitude A (to 1 %, in (0, 0.6]) with a certified design."""
    number = number_in("6.2", value, 1e-6, 0.6, "A")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    return largest_certified("6.2", case, base, "ref_amp", number, rel=0.01)


@setting_keyword
def fast_robot(answer, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 6.3: (v_c, α_xy), v_c ∈ [0.5, 10] m/s, α_xy ∈ [1, 200], certified at v_max = 4 m/s under (91).

    Posed in (91)'s reading of the Coriolis coefficient (a2, ``coriolis="eq91"``): under (90)'s 2·a2 no
    α > 0 fits (20) once v_c covers 4 m/s.
    """
    pair = vector_of("6.3", answer, 2, "(v_c, α_xy)")
    if isinstance(pair, Feedback):
        return pair
    v_c, alpha = (float(v) for v in pair)
    if not (0.5 <= v_c <= 10.0 and 1.0 <= alpha <= 200.0):
        return Feedback("6.3", False, f"need v_c in [0.5, 10] and α_xy in [1, 200], got ({v_c:g}, {alpha:g})")
    case, base = _case(setting)
    design, error = attempt(case, {**base, "v_max": 4.0, "v_c": v_c, "alpha_xy": alpha, "coriolis": "eq91"})
    if design is None:
        return Feedback("6.3", False, f"no design: {error}")
    if design.certified:
        return Feedback("6.3", True, f"certified at v_max = 4 m/s with v_c = {v_c:g}, α_xy = {alpha:g} (91)")
    hint = " (raise v_c to the new v_max)" if "coriolis_bound" in design.failures() else ""
    return Feedback("6.3", False, "solved, not certified: " + ", ".join(design.failures()) + hint)


def rise_time(value, *, omega: float = 5.0) -> Feedback:
    """Exercise 6.4 (pen and paper): the 10 %–90 % rise time of one step 1 + tanh(ωt − ϕ) at ω = 5.

    The derivation gives ln 9/ω; the checker finds the two crossings of the step numerically (brentq on
    the ``omr`` case's reference r₂ at ``ref_omega = omega``), to 0.1 %.
    """
    number = number_in("6.4", value, 1e-6, 100.0, "the rise time")
    if isinstance(number, Feedback):
        return number
    case, base = _case({"ref_omega": omega})
    r2 = case.references(base)[1]
    centre = float(r2.switch_times()[0])
    before, after = r2(centre - 50.0 / omega), r2(centre + 50.0 / omega)

    def crossing(share: float) -> float:
        level = before + share * (after - before)
        return brentq(lambda t: r2(t) - level, centre - 50.0 / omega, centre + 50.0 / omega, xtol=1e-12)

    measured = crossing(0.9) - crossing(0.1)
    if abs(number - measured) <= 1e-3 * measured:
        return Feedback("6.4", True, f"{number:.5g} s matches the measured 10 %–90 % time {measured:.5g} s")
    if math.isclose(number, 0.5 * measured, rel_tol=1e-3):
        return Feedback("6.4", False, f"{number:.5g} s is half of it: the step runs from tanh = −0.8 to +0.8")
    if math.isclose(number, 2.0 / omega, rel_tol=1e-3):
        return Feedback(
            "6.4", False, f"2/ω = {number:.5g} s is the rough duration: solve tanh(ωt − ϕ) = ±0.8"
        )
    return Feedback("6.4", False, f"{number:.5g} s differs from the measured 10 %–90 % time {measured:.5g} s")
