"""ccbook.studies._feasibility: a design here, over a grid, the largest and smallest value with one."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.studies._feasibility import (
    CERTIFIED,
    INFEASIBLE,
    MAX_CELLS,
    NOT_CERTIFIED,
    attempt,
    certified_at,
    design_at,
    feasibility_grid,
    largest,
    smallest,
)
from ccbook.views._feasibility import feasibility_grid as panel_grid


class Threshold:
    """A case with one parameter u in [0, 100]: certified up to ``certified``, feasible up to ``feasible``.

    ``inaccurate`` solves (at the start) stop at an inaccurate status; ``values`` records every solve.
    """

    name = "threshold"

    def __init__(self, certified=2.0, feasible=3.0, inaccurate=0):
        self.limits, self.inaccurate, self.values = (certified, feasible), inaccurate, []

    def parse(self, values):
        values = {"u": 1.0, "v": 0.0, **dict(values)}
        u = values["u"][0] if isinstance(values["u"], tuple) else values["u"]
        if not 0.0 <= u <= 100.0:
            raise InvalidInput("u", u, "must lie in [0, 100]")
        return values

    def design(self, params, form=None):
        u = params["u"][0] if isinstance(params["u"], tuple) else params["u"]
        self.values.append(u)
        if self.inaccurate > 0:
            self.inaccurate -= 1
            raise InfeasibleDesign(self.name, "stopped early", status="optimal_inaccurate")
        if u + params["v"] > self.limits[1]:
            raise InfeasibleDesign(self.name, f"u = {u} is too large")
        return SimpleNamespace(feasible=True, certified=u + params["v"] <= self.limits[0], form=form)


def test_attempt_returns_the_design_or_the_error_that_says_why():
    case = Threshold()
    design, error = attempt(case, {"u": 1.0}, form="valid")
    assert error is None and design.certified and design.form == "valid"
    design, error = attempt(case, {"u": 5.0})
    assert design is None and isinstance(error, InfeasibleDesign) and "too large" in str(error)
    design, error = attempt(case, {"u": -1.0})
    assert design is None and isinstance(error, InvalidInput) and case.values == [1.0, 5.0]
    assert design_at(case, {"u": 2.5}).feasible and design_at(case, {"u": 7.0}) is None


def test_an_inaccurate_stop_is_retried_with_the_floats_nudged():
    case = Threshold(inaccurate=2)
    assert design_at(case, {"u": 1.0}, retries=2) is not None
    assert case.values == [1.0, 1.0 * (1 + 1e-9), 1.0 * (1 + 1e-9) ** 2]
    case = Threshold(inaccurate=1)
    assert design_at(case, {"u": 1.0}) is None and case.values == [1.0]  # retries=0: one solve
    case = Threshold(inaccurate=5)
    assert design_at(case, {"u": 1.0}, retries=2) is None and len(case.values) == 3


def test_certified_at_asks_for_every_hypothesis_or_only_the_lmis():
    case = Threshold()
    assert certified_at(case, {"u": 2.0}) and not certified_at(case, {"u": 2.5})
    assert certified_at(case, {"u": 2.5}, need="feasible")
    assert not certified_at(case, {"u": 3.5}, need="feasible")
    assert not certified_at(case, {"u": 1e3})  # not admissible: no design there
    with pytest.raises(InvalidInput, match="need"):
        certified_at(case, {"u": 1.0}, need="stable")


def test_largest_is_the_last_value_that_passed_within_tol_and_bounded_before_work():
    case = Threshold(certified=math.pi, feasible=50.0)
    value = largest(case, {}, "u", 0.0, 10.0, tol=1e-3)
    assert math.pi - 1e-3 <= value <= math.pi and value in case.values
    assert len(case.values) <= 2 + math.ceil(math.log2(10.0 / 1e-3))
    assert largest(case, {}, "u", 0.0, 3.0, tol=1e-3) == 3.0  # hi passes: hi
    feasible = largest(Threshold(), {}, "u", 0.0, 10.0, tol=1e-3, need="feasible")
    assert 3.0 - 1e-3 <= feasible <= 3.0
    shifted = largest(Threshold(), {"v": 1.0}, "u", 0.0, 10.0, tol=1e-3)  # the other parameters count
    assert 1.0 - 1e-3 <= shifted <= 1.0


def test_smallest_mirrors_largest_with_the_same_midpoints():
    """smallest(lo, hi) tests -largest(-hi, -lo)'s values: the classic bisection, mirrored exactly."""

    class Above(Threshold):
        def design(self, params, form=None):
            self.values.append(params["u"])
            if params["u"] < math.e:
                raise InfeasibleDesign(self.name, "too small")
            return SimpleNamespace(feasible=True, certified=True)

    case = Above()
    value = smallest(case, {}, "u", 0.5, 9.5, tol=1e-4)
    assert math.e <= value <= math.e + 1e-4
    lo, hi, expected = 0.5, 9.5, [9.5, 0.5]
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        expected.append(mid)
        lo, hi = (lo, mid) if mid >= math.e else (mid, hi)
    assert case.values == expected and value == hi


def test_a_search_refuses_bad_brackets_before_any_solve():
    case = Threshold()
    for kwargs, words in (
        ({"lo": 0.0, "hi": 200.0, "tol": 1e-3}, "must lie in"),  # the case does not admit hi
        ({"lo": 2.0, "hi": 1.0, "tol": 1e-3}, "must exceed lo"),
        ({"lo": 0.0, "hi": 1.0}, "tol or step"),
        ({"lo": 0.0, "hi": 1.0, "tol": 1e-3, "step": 0.1}, "tol or step"),
        ({"lo": 0.0, "hi": 1.0, "tol": 1e-14}, "above the limit"),  # 47 halvings > MAX_BISECTION
        ({"lo": 0.0, "hi": 1.0, "tol": -1.0}, "positive"),
        ({"lo": 0.05, "hi": 1.0, "step": 0.1}, "multiple of step"),
        ({"lo": 0.0, "hi": 1.0, "tol": 1e-3, "need": "stable"}, "need"),
    ):
        with pytest.raises(InvalidInput, match=words):
            largest(case, {}, "u", **kwargs)
    assert case.values == []
    with pytest.raises(InfeasibleDesign, match="no certified design at u = 5"):
        largest(case, {}, "u", 5.0, 10.0, tol=1e-3)
    with pytest.raises(InfeasibleDesign, match="upper end"):
        smallest(case, {}, "u", 5.0, 10.0, tol=1e-3)


def test_a_search_on_a_grid_tests_only_multiples_of_step():
    case = Threshold(certified=0.1627)
    value = largest(case, {}, "u", 0.150, 0.200, step=1e-3)
    assert value == 162 * 1e-3 and all(abs(v * 1e3 - round(v * 1e3)) < 1e-9 for v in case.values)
    assert len(case.values) <= 2 + math.ceil(math.log2(50))
    assert smallest(Threshold(), {}, "u", 0.0, 3.0, step=0.25, need="feasible") == 0.0


def test_as_value_maps_the_searched_number_to_the_parameter():
    case = Threshold(certified=0.37)
    seen = []

    def pair(s):
        seen.append(s)
        return (s, s)

    value = largest(case, {}, "u", 0.1, 0.9, tol=1e-3, as_value=pair)
    assert 0.37 - 1e-3 <= value <= 0.37 and seen[:2] == [0.1, 0.9]


def test_the_grid_is_the_panels_map_and_bounded_before_work():
    case = Threshold()
    grid = feasibility_grid(case, {}, ("u", [1.0, 2.5, 4.0]), ("v", [0.0, 0.75]))
    np.testing.assert_array_equal(
        grid, [[CERTIFIED, NOT_CERTIFIED, INFEASIBLE], [CERTIFIED, INFEASIBLE, INFEASIBLE]]
    )
    panel = panel_grid(case, case.parse({}), "u", [1.0, 2.5, 4.0], "v", [0.0, 0.75])
    np.testing.assert_array_equal(grid, panel)
    done = []
    feasibility_grid(case, {}, ("u", [1.0]), ("v", [0.0, 1.0]), progress=lambda k, n: done.append((k, n)))
    assert done == [(1, 2), (2, 2)]
    calls = len(case.values)
    side = int(math.isqrt(MAX_CELLS)) + 1
    with pytest.raises(InvalidInput, match="at most"):
        feasibility_grid(case, {}, ("u", np.linspace(0, 1, side)), ("v", np.linspace(0, 1, side)))
    assert len(case.values) == calls


def test_a_real_case_by_name_and_by_instance():
    demo = get_case("saturation-demo")
    assert certified_at("saturation-demo", {"u_max": 1.0}) and certified_at(demo, {"u_max": 1.0})
    design, error = attempt(demo, {"u_max": 0.01})
    assert design is None and "infeasible" in error.reason
    u = smallest(demo, {}, "u_max", 0.05, 3.0, tol=1e-3, need="feasible")
    assert design_at(demo, {"u_max": u}) is not None and design_at(demo, {"u_max": u - 1e-3}) is None
