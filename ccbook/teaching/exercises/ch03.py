"""Checkers of notebook 03 (chapter 3: integral sliding mode and attractive ellipsoids, the pendulum).

All use the ``pendulum`` case (section 3.4) at its defaults unless ``setting`` overrides them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.core.sets import Ellipsoid
from ccbook.teaching.exercises._feedback import Feedback, number_in, smallest_with_design

__all__ = ["smallest_u_max", "tau_for_pinv", "unmatched_d1", "norm_bound"]


def _case(setting: Mapping[str, Any] | None):
    case = get_case("pendulum")
    return case, case.parse(dict(setting or {}))


@setting_keyword
def smallest_u_max(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 3.1: the smallest u_max (to 1 %, in [1, 20] N·m) for which Theorem 1's design exists.

    Property: a design exists at 1.01·value and none at 0.99·value.
    """
    number = number_in("3.1", value, 1.0, 20.0, "u_max")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    return smallest_with_design("3.1", case, base, "u_max", number, unit=" N·m")


@setting_keyword
def tau_for_pinv(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 3.2: the τ (in (0, 1]) that makes the continuous ISM (25) with G = B̄† reproduce G = B̄ᵀ.

    Property: the two closed-loop runs (G = B̄ᵀ with the case's τ, G = B̄† with ``value``) agree to 1e-6.
    """
    number = number_in("3.2", value, 1e-9, 1.0, "τ")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    design = case.design(base)
    ref = case.run(design, base, controller="ism-continuous")
    other_params = case.parse({**base, "G": "pinv", "tau": number})
    other = case.run(case.design(other_params), other_params, controller="ism-continuous")
    gap = float(np.max(np.abs(ref.x - other.x)))
    if gap < 1e-6:
        return Feedback("3.2", True, f"the runs agree to {gap:.1e}")
    return Feedback("3.2", False, f"the runs differ by up to {gap:.2e} (τ scales with s = G z)")


@setting_keyword
def unmatched_d1(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 3.3: a d1 in [−2, 2] with D = (d1, 1) for which the ISM no longer drives e_y to zero.

    Property: with the default design and the disturbance also entering ẋ₁, max |r − x₁| over the
    last 2 s exceeds 10⁻².
    """
    number = number_in("3.3", value, -2.0, 2.0, "d1")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    design = case.design(base)
    run = case.run(design, case.parse({**base, "D": (number, 1.0)}), controller="ism")
    tail = int(round(2.0 / base["dt"]))
    late = float(np.max(np.abs(base["r"] - run.x[-tail:, 0])))
    if late > 1e-2:
        return Feedback("3.3", True, f"late error {late:.2e} > 10⁻²: the unmatched part is not rejected")
    return Feedback("3.3", False, f"late error {late:.1e} ≤ 10⁻²: still rejected; try a larger |d1|")


@setting_keyword
def norm_bound(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 3.4 (pen and paper): max ‖z‖ over ℰ(R) of the default design, the quantity (20) needs.

    Property: the value bounds ‖z‖ on 50 000 random boundary points of ℰ(R) and exceeds their largest
    norm by at most 0.5 % (a bound that holds and is tight).
    """
    number = number_in("3.4", value, 0.0, 1e3, "max ‖z‖")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    safe = Ellipsoid(case.design(base).matrices["R"])
    points = safe.sample_boundary(np.random.default_rng(0), 50_000)
    sampled = float(np.linalg.norm(points, axis=1).max())
    if number < sampled * (1 - 1e-9):
        return Feedback(
            "3.4", False, f"‖z‖ reaches {sampled:.5g} on ℰ(R), above {number:.5g} (λ_max is the wrong end)"
        )
    if number > 1.005 * sampled:
        return Feedback("3.4", False, f"{number:.5g} holds but is loose: ‖z‖ reaches {sampled:.5g}")
    return Feedback("3.4", True, f"{number:.5g} bounds ‖z‖ on ℰ(R) (largest sampled {sampled:.5g})")
