"""Checkers for the exercises of notebook 06 (case ``omr``): each tests a property of the answer.

A checker returns a short sentence: ``"correct"`` or why not (``None`` means "not attempted yet").
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ccbook.errors import CcbookError

__all__ = ["certified", "check_largest_delta", "check_largest_amplitude", "check_fast_robot"]


def certified(case, params: Mapping[str, Any], **changes) -> bool:
    """Whether the setting ``params`` updated with ``changes`` has a certified design."""
    try:
        return case.design(case.parse({**params, **changes})).certified
    except CcbookError:
        return False


def _threshold(case, params, key: str, *, value, what: str) -> str:
    if value is None:
        return f"{what}: not attempted yet"
    value = float(value)
    if value <= 0:
        return f"{what}: the answer must be positive"
    below, above = (
        certified(case, params, **{key: 0.99 * value}),
        certified(case, params, **{key: 1.01 * value}),
    )
    if below and not above:
        return "correct"
    return "too small: 1 % more is still certified" if above else "too large: 1 % less is not certified"


def check_largest_delta(case, params, value) -> str:
    """Exercise 1: the largest damping uncertainty δ_I (to 1 %) with a certified design."""
    return _threshold(case, params, "delta_I", value=value, what="exercise 1")


def check_largest_amplitude(case, params, value) -> str:
    """Exercise 2: the largest reference amplitude A (to 1 %) with a certified design."""
    return _threshold(case, params, "ref_amp", value=value, what="exercise 2")


def check_fast_robot(case, params, v_c, *, alpha_xy) -> str:
    """Exercise 3: (v_c, α_xy) that certify the design when the velocity bound is v_max = 4 m/s."""
    if v_c is None or alpha_xy is None:
        return "exercise 3: not attempted yet"
    try:
        design = case.design(case.parse({**params, "v_max": 4.0, "v_c": v_c, "alpha_xy": alpha_xy}))
    except CcbookError as exc:
        return f"no design: {exc}"
    return "correct" if design.certified else "not certified: " + ", ".join(design.failures())
