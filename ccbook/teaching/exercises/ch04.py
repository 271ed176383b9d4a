"""Checkers of notebook 04 (chapter 4: the interval predictor and the switched law, ``ip-example``).

All use the ``ip-example`` case (section 4.4, read with c₂₁ = 0.02) at its defaults unless ``setting``
overrides them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from ccbook._validation import setting_keyword
from ccbook.cases import get_case
from ccbook.cases.ip_example import inclusion_violations
from ccbook.studies._feasibility import certified_at, design_at
from ccbook.teaching.exercises._feedback import Feedback, number_in, vector_of

__all__ = ["smallest_h", "tuning", "smallest_bias", "steady_width"]

TUNING_H = 0.15


def _case(setting: Mapping[str, Any] | None):
    case = get_case("ip-example")
    return case, case.parse(dict(setting or {}))


def _has_design(case, base: Mapping[str, Any], h: float) -> bool:
    """A dissipation-form design at ``h`` (an inaccurate solve is re-tried, not taken as "none")."""
    return certified_at(case, {**base, "form": "dissipation", "h": h}, need="feasible", retries=2)


@setting_keyword
def smallest_h(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 4.1: the smallest h (a multiple of 10⁻³ in (0, 0.5]) with a dissipation-form design.

    Property: at the case's α and μ, the form ``"dissipation"`` has a design at h and none at h − 10⁻³,
    nor at any multiple of 0.01 below h (the feasibility of Lemma 6 in h is not monotone).
    """
    number = number_in("4.1", value, 1e-3, 0.5, "h")
    if isinstance(number, Feedback):
        return number
    steps = round(number * 1e3)
    if abs(number * 1e3 - steps) > 1e-6:
        return Feedback("4.1", False, f"h must be a multiple of 10⁻³, got {number:g}")
    case, base = _case(setting)
    here = _has_design(case, base, steps * 1e-3)
    below = steps > 1 and _has_design(case, base, (steps - 1) * 1e-3)
    if here and not below:
        # feasibility in h is not monotone: no multiple of 0.01 below the answer may have a design either
        lower = next((k for k in range(10, steps - 1, 10) if _has_design(case, base, k * 1e-3)), None)
        if lower is not None:
            return Feedback(
                "4.1", False, f"a design also exists at h = {lower * 1e-3:.3f}, below {number:.3f}"
            )
        return Feedback(
            "4.1", True, f"a design exists at h = {number:.3f} and none at {number - 1e-3:.3f} or below"
        )
    if not here:
        return Feedback("4.1", False, f"no design at h = {number:.3f}")
    return Feedback(
        "4.1", False, f"a design still exists at h = {number - 1e-3:.3f}: the smallest h is smaller"
    )


@setting_keyword
def tuning(answer, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 4.2: (α, μ), α ∈ [10⁻³, 0.5], μ ∈ [1, 10³], with a dissipation design at h = 0.15 and ℛ ⊂ 𝒳.

    Property: the design of the form ``"dissipation"`` exists (LMIs solved and re-checked; an inaccurate
    solver status is re-solved, not taken as infeasible) and its check ``safe_set_in_constraints`` passes.
    """
    pair = vector_of("4.2", answer, 2, "(α, μ)")
    if isinstance(pair, Feedback):
        return pair
    alpha, mu = (float(v) for v in pair)
    if not (1e-3 <= alpha <= 0.5 and 1.0 <= mu <= 1e3):
        return Feedback("4.2", False, f"need α in [0.001, 0.5] and μ in [1, 1000], got ({alpha:g}, {mu:g})")
    case, base = _case(setting)
    values = {**base, "form": "dissipation", "h": TUNING_H, "alpha": alpha, "r0_bound": mu}
    design = design_at(case, values, retries=2)
    if design is None or not design.feasible:
        return Feedback("4.2", False, f"no design at h = {TUNING_H} with α = {alpha:g}, μ = {mu:g}")
    check = design.checks["safe_set_in_constraints"]
    if not check.passed:
        return Feedback("4.2", False, f"feasible, but ℛ leaves 𝒳 (max r_i ẑ over ℛ = {check.value:.3g} > 1)")
    return Feedback("4.2", True, f"feasible at h = {TUNING_H} and ℛ ⊂ 𝒳 (max r_i ẑ = {check.value:.3g})")


def _breaks(case, design, base, bias: float) -> bool:
    run = case.run(design, case.parse({**base, "w_bias": bias, "t_final": 4.0}), controller="switched")
    return inclusion_violations(run) > 0


@setting_keyword
def smallest_bias(value, *, design=None, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 4.3: the smallest w_bias > 0 (to 5 %, in (0, 5]) that breaks the inclusion at h = 0.2 in 4 s.

    Property: the switched run with the certified design at h = 0.2 (``design``, solved here if not
    given) has inclusion violations at ``value`` and none at 0.95·``value``.
    """
    number = number_in("4.3", value, 1e-6, 5.0, "w_bias")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    base = {**base, "h": 0.2}
    design = design if design is not None else case.design(base)
    here, below = _breaks(case, design, base, number), _breaks(case, design, base, 0.95 * number)
    if here and not below:
        return Feedback(
            "4.3", True, f"the inclusion fails at w_bias = {number:.4g}, not at 0.95·{number:.4g}"
        )
    if not here:
        return Feedback(
            "4.3", False, f"x stays in its interval at w_bias = {number:.4g}: the threshold is larger"
        )
    return Feedback(
        "4.3", False, f"the inclusion already fails at 0.95·{number:.4g}: the threshold is smaller"
    )


@setting_keyword
def steady_width(value, *, setting: Mapping[str, Any] | None = None) -> Feedback:
    """Exercise 4.4 (pen and paper): the width x̄₁ − x̲₁ the predictor (31) approaches while it contains 0.

    The derivation gives e∞ = −(A₀ + ΔA⁺ + ΔA⁻)⁻¹|D|(w̄ − w̲); the checker instead integrates the
    predictor (31) with u = 0 from the interval [−1, 1]² for 80 s (scipy, rtol 1e-10) and compares to 0.1 %.
    """
    number = number_in("4.4", value, 0.0, 1e3, "x̄₁ − x̲₁")
    if isinstance(number, Feedback):
        return number
    case, base = _case(setting)
    ip = case.predictor(base)
    n = ip.n
    start = np.concatenate([-np.ones(n), np.ones(n)])
    end = solve_ivp(lambda t, z: ip.velocity(z, np.zeros(ip.p)), (0.0, 80.0), start, rtol=1e-10, atol=1e-12)
    width = float(end.y[n, -1] - end.y[0, -1])
    if abs(number - width) <= 1e-3 * width:
        return Feedback("4.4", True, f"{number:.5g} matches the integrated predictor's width {width:.5g}")
    spread = np.abs(ip.D) @ (ip.w_hi - ip.w_lo)
    only_a0 = float(-np.linalg.solve(ip.calA0[:n, :n], spread)[0])
    if math.isclose(number, only_a0, rel_tol=1e-3):
        return Feedback("4.4", False, f"{number:.5g} uses A₀ alone: the vertices add ΔA⁺ + ΔA⁻ to the width")
    return Feedback("4.4", False, f"{number:.5g} differs from the integrated predictor's width {width:.5g}")
