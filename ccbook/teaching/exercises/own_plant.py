"""Checkers of the "your own plant" exercises (notebooks 02, 03 and 05): the DC motor of notebook 00.

The motor: state x = (angle θ [rad], speed ω [rad/s]), input the voltage V; with the electrical time
constant neglected, θ̇ = ω, ω̇ = −ω/τ + (k/τ)V with τ = 0.5 s and k = 0.5 rad/s per V, i.e.
A = [[0, 1], [0, −2]], B = (0, 1)ᵀ; the box |θ| ≤ 1.5, |ω| ≤ 1.5 and a 6 V supply (:data:`MOTOR`).
Each exercise asks for the smallest u_max (to 1 %) for which the chapter's design *certifies* its
setting (:data:`SETTINGS`); the checker tests that property at 1.01 and 0.99 times the answer.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import setting_keyword
from ccbook.cases.custom import from_matrices
from ccbook.studies._feasibility import certified_at
from ccbook.teaching.exercises._feedback import Feedback, number_in

__all__ = ["MOTOR", "SETTINGS", "motor", "smallest_u_max"]

MOTOR = {
    "A": np.array([[0.0, 1.0], [0.0, -2.0]]),
    "B": np.array([[0.0], [1.0]]),
    "box": (1.5, 1.5),
    "u_max": 6.0,
}

#: the setting of each exercise: method, extra arguments of ``from_matrices``, exercise number
SETTINGS = {
    "saturation": ({"x0": (1.0, 1.0)}, "2.5"),
    "ism": ({"C": [[1.0, 0.0]], "w_bar": 0.5, "r": 0.3}, "3.5"),
    "sampled": ({"w_bar": 0.2}, "5.own"),
}

_RANGE = (0.05, 6.0)


def motor(method: str, **overrides: Any):
    """The case of ``method`` on the DC motor in the exercise's setting (``overrides`` replace arguments)."""
    if method not in SETTINGS:
        from ccbook.errors import InvalidInput

        raise InvalidInput("method", method, "must be one of " + ", ".join(SETTINGS))
    return from_matrices(method, **{**MOTOR, **SETTINGS[method][0], **overrides})


@setting_keyword
def smallest_u_max(method: str, value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """The smallest u_max (to 1 %) for which the ``method`` design of the motor is certified.

    Property: certified at 1.01·value and not at 0.99·value. Range: 0.05 ≤ value ≤ 6 (the supply).
    ``setting`` override other parameters of the setting.
    """
    exercise = SETTINGS[method][1] if method in SETTINGS else "own plant"
    if method not in SETTINGS:
        return Feedback(exercise, False, f"method must be one of {', '.join(SETTINGS)}, got {method!r}")
    number = number_in(exercise, value, *_RANGE, "u_max")
    if isinstance(number, Feedback):
        return number
    case = motor(method)
    base = case.parse(dict(setting or {}))
    above = certified_at(case, {**base, "u_max": 1.01 * number}, retries=2)
    below = certified_at(case, {**base, "u_max": 0.99 * number}, retries=2)
    if above and not below:
        return Feedback(exercise, True, f"certified at 1.01·{number:.4g} V and not at 0.99·{number:.4g} V")
    if not above:
        return Feedback(
            exercise, False, f"not certified even at 1.01·{number:.4g} V: the threshold is larger"
        )
    return Feedback(exercise, False, f"still certified at 0.99·{number:.4g} V: the threshold is smaller")
