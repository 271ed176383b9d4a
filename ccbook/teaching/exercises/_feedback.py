"""The verdict of an exercise checker and the shared checks of an answer's form."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ccbook.studies._feasibility import certified_at

__all__ = ["Feedback", "NOT_ATTEMPTED", "number_in", "vector_of", "smallest_with_design", "largest_certified"]

NOT_ATTEMPTED = "not attempted yet: replace the None in the answer cell"


@dataclass(frozen=True)
class Feedback:
    """What a checker says about one answer.

    Attributes
    ----------
    exercise : str
        E.g. ``"2.1"`` (chapter 2, exercise 1).
    passed : bool
    message : str
        Specific: what was tested and what the answer gave.
    """

    exercise: str
    passed: bool
    message: str

    def __bool__(self) -> bool:
        return self.passed

    def __str__(self) -> str:
        return f"Exercise {self.exercise}: {'correct' if self.passed else 'not yet'} — {self.message}"

    def _repr_html_(self) -> str:
        colour = "#2ca02c" if self.passed else "#d62728"
        verdict = "correct" if self.passed else "not yet"
        return f"<b style='color:{colour}'>Exercise {self.exercise}: {verdict}</b> — {self.message}"

    def require(self) -> Feedback:
        """Print the feedback; raise ``AssertionError`` with it unless the answer passed (autograding)."""
        print(self)
        if not self.passed:
            raise AssertionError(str(self))
        return self


def number_in(exercise: str, value: Any, low: float, high: float, what: str) -> Feedback | float:
    """``value`` as a float if it is a finite number in [low, high]; else the Feedback that says why."""
    if value is None:
        return Feedback(exercise, False, NOT_ATTEMPTED)
    try:
        number = float(value)
    except (TypeError, ValueError):
        return Feedback(exercise, False, f"{what} must be a number, got {value!r}")
    if not math.isfinite(number) or not low <= number <= high:
        return Feedback(exercise, False, f"{what} must lie in [{low:g}, {high:g}], got {number:g}")
    return number


def vector_of(exercise: str, value: Any, size: int, what: str) -> Feedback | np.ndarray:
    """``value`` as a finite float vector of length ``size``; else the Feedback that says why."""
    if value is None:
        return Feedback(exercise, False, NOT_ATTEMPTED)
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        return Feedback(exercise, False, f"{what} must be {size} numbers, got {value!r}")
    if arr.size != size or not np.all(np.isfinite(arr)):
        return Feedback(exercise, False, f"{what} must be {size} finite numbers, got {value!r}")
    return arr


def smallest_with_design(exercise: str, case, setting, key: str, value: float, *, unit: str = "") -> Feedback:
    """Feedback on ``value`` as the smallest ``key`` (to 1 %) at which ``case`` has a design.

    Property: a design exists at 1.01·value and none at 0.99·value (a solve that stops at an inaccurate
    status is re-tried, see :func:`ccbook.studies._feasibility.attempt`).
    """
    above = certified_at(case, {**setting, key: 1.01 * value}, need="feasible", retries=2)
    below = certified_at(case, {**setting, key: 0.99 * value}, need="feasible", retries=2)
    if above and not below:
        return Feedback(
            exercise, True, f"a design exists at 1.01·{value:.4g}{unit} and none at 0.99·{value:.4g}"
        )
    if not above:
        return Feedback(exercise, False, f"no design even at 1.01·{value:.4g}{unit}: the threshold is larger")
    return Feedback(
        exercise, False, f"a design still exists at 0.99·{value:.4g}{unit}: the threshold is smaller"
    )


def largest_certified(
    exercise: str, case, setting, key: str, value: float, *, rel: float, unit: str = ""
) -> Feedback:
    """Feedback on ``value`` as the largest ``key`` with a certified design, to the relative ``rel``.

    Property: certified at (1 − rel)·value and not at (1 + rel)·value.
    """
    lo, hi = (1 - rel) * value, (1 + rel) * value
    below, above = certified_at(case, {**setting, key: lo}), certified_at(case, {**setting, key: hi})
    if below and not above:
        return Feedback(exercise, True, f"certified at {lo:.4g}{unit}, not at {hi:.4g}{unit}")
    if above:
        return Feedback(exercise, False, f"still certified at {hi:.4g}{unit}: the largest {key} is larger")
    return Feedback(exercise, False, f"not certified even at {lo:.4g}{unit}: the largest {key} is smaller")
