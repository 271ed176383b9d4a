"""The shared verdict of a "largest value to 1 %" exercise: certified just below, not just above."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ccbook.errors import CcbookError
from ccbook.teaching.exercises.feedback import Feedback

__all__ = ["certified", "largest"]


def certified(case, params: Mapping[str, Any], **changes) -> bool:
    """Whether ``params`` updated with ``changes`` has a certified design (no design counts as False)."""
    try:
        return bool(case.design(case.parse({**params, **changes})).certified)
    except CcbookError:
        return False


def largest(exercise: str, case, params, key: str, value: float, *, rel: float, unit: str = "") -> Feedback:
    """Feedback on ``value`` as the largest ``key`` with a certified design, to the relative ``rel``.

    Property: certified at (1 − rel)·value and not at (1 + rel)·value.
    """
    lo, hi = (1 - rel) * value, (1 + rel) * value
    below, above = certified(case, params, **{key: lo}), certified(case, params, **{key: hi})
    if below and not above:
        return Feedback(exercise, True, f"certified at {lo:.4g}{unit}, not at {hi:.4g}{unit}")
    if above:
        return Feedback(exercise, False, f"still certified at {hi:.4g}{unit}: the largest {key} is larger")
    return Feedback(exercise, False, f"not certified even at {lo:.4g}{unit}: the largest {key} is smaller")
