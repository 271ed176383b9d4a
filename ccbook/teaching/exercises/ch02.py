"""Checkers of notebook 02 (chapter 2: sets, saturation and Lemma 3, the safe ellipsoid).

All four use the ``saturation-demo`` case: ẋ = Ax + Bσ(u), A = [[0, 1], [1, 0]], B = (0, 1)ᵀ, the box
|x_i| ≤ x̄_i and the design of Lemma 3 through x0 (section 2.3).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.core.sets import Ellipsoid
from ccbook.sim._controllers import dead_zone
from ccbook.teaching.exercises._feedback import Feedback, number_in, smallest_with_design, vector_of

__all__ = ["smallest_u_max", "outside_start", "sector_counterexample", "projection_bound"]


def _case(setting: Mapping[str, Any] | None):
    case = get_case("saturation-demo")
    return case, case.parse(dict(setting or {}))


@setting_keyword
def smallest_u_max(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 2.1: ``value`` is the smallest u_max (to 1 %) with a design through x0.

    Property: a design exists at 1.01·value and none at 0.99·value. Range: 0.05 ≤ value ≤ 3.
    """
    number = number_in("2.1", value, 0.05, 3.0, "u_max")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    return smallest_with_design("2.1", case, base, "u_max", number, unit="")


@setting_keyword
def outside_start(x, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 2.2: a start x ∉ ℰ(R) with x₁ < 0 from which σ(Kx) reaches the origin inside the box.

    Property: xᵀRx > 1, x₁ < 0, the run (10 s, the case's step) stays in the box and ends with ‖x‖ < 1e-3.
    """
    start = vector_of("2.2", x, 2, "the start")
    if isinstance(start, Feedback):
        return start
    case, base = _case({**dict(setting or {}), "u_max": 1.0})
    design = case.design(base)
    safe = Ellipsoid(design.matrices["R"])
    if safe.contains(start):
        return Feedback("2.2", False, f"x is inside ℰ(R) (xᵀRx = {safe.level(start):.3f} ≤ 1)")
    if start[0] >= 0:
        return Feedback("2.2", False, "x₁ must be negative (the start in the notebook's text has x₁ > 0)")
    run = case.run(design, base, start)
    box = case.polytope(base)
    if not np.all(box.contains(run.x)):
        return Feedback("2.2", False, "the run leaves the box")
    end = float(np.linalg.norm(run.x[-1]))
    if end >= 1e-3:
        return Feedback("2.2", False, f"the run does not reach the origin (‖x(10)‖ = {end:.2e})")
    return Feedback("2.2", True, f"xᵀRx = {safe.level(start):.3f} > 1, yet the run converges inside the box")


def sector_counterexample(alpha, beta, *, u_max: float = 1.0) -> Feedback:
    """Exercise 2.3: scalars ᾱ, β̄ with ᾱ − β̄ ∉ 𝒰 for which φ(ᾱ)(φ(ᾱ) + β̄) > 0 (Lemma 3 fails).

    φ(u) = σ(u) − u is the dead zone of section 2.3 and 𝒰 = [−u_max, u_max].
    """
    a = number_in("2.3", alpha, -1e6, 1e6, "ᾱ")
    if isinstance(a, Feedback):
        return a
    b = number_in("2.3", beta, -1e6, 1e6, "β̄")
    if isinstance(b, Feedback):
        return b
    if abs(a - b) <= u_max:
        return Feedback("2.3", False, f"ᾱ − β̄ = {a - b:g} lies in 𝒰: Lemma 3 applies there")
    phi = float(dead_zone(a, u_max))
    value = phi * (phi + b)
    if value > 0:
        return Feedback("2.3", True, f"φ(ᾱ)(φ(ᾱ) + β̄) = {value:g} > 0 with ᾱ − β̄ = {a - b:g} ∉ 𝒰")
    return Feedback("2.3", False, f"φ(ᾱ)(φ(ᾱ) + β̄) = {value:g} ≤ 0: the inequality still holds")


@setting_keyword
def projection_bound(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 2.4 (pen and paper): the largest x₁ + x₂ on ℰ(R) for the design at u_max = 1, to 0.1 %.

    The derivation gives the support function √(cᵀR⁻¹c), c = (1, 1); the checker compares with the
    largest x₁ + x₂ over 20 000 boundary points of ℰ(R), independent of that formula.
    """
    number = number_in("2.4", value, 0.0, 100.0, "max (x₁ + x₂)")
    if isinstance(number, Feedback):
        return number
    case, base = _case({**dict(setting or {}), "u_max": 1.0})
    safe = Ellipsoid(case.design(base).matrices["R"])
    sampled = float(safe.boundary(20_000).sum(axis=1).max())
    if abs(number - sampled) <= 1e-3 * sampled:
        return Feedback("2.4", True, f"{number:.5g} matches the boundary's largest x₁ + x₂ = {sampled:.5g}")
    return Feedback("2.4", False, f"{number:.5g} differs from the boundary's largest x₁ + x₂ = {sampled:.5g}")
