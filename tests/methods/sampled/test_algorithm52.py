"""Algorithm 5.2 (ccbook.methods.sampled._algorithm52): the bracket search, the grid cold and warm."""

import numpy as np
import pytest

from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.sampled._algorithm52 import grid_boundary, largest_feasible


def _threshold(limit, calls):
    def test(h):
        calls.append(h)
        return limit - h, ("sol" if h <= limit else None)

    return test


@pytest.mark.parametrize("limit", [0.0137, 0.05, 0.2999, 0.31])
def test_every_start_finds_the_largest_grid_point_below_a_threshold(limit):
    lo, hi, step = 0.001, 0.3, 0.005
    grid = lo + step * np.arange(int((hi - lo) / step) + 1)
    expected = grid[grid <= limit].max()
    for start in (None, lo, 0.02, limit, 0.1, hi, 5.0, -1.0):
        calls = []
        h, found, tests, h_fail = grid_boundary(_threshold(limit, calls), lo, hi, step=step, start=start)
        assert h == pytest.approx(expected, abs=1e-12) and found == "sol"
        assert tests == len(set(calls)) == len(calls) <= grid.size  # no period solved twice
        if expected < grid[-1]:
            assert h_fail == pytest.approx(expected + step) and h_fail > limit  # tested and failed
            assert h_fail in calls
        else:
            assert np.isnan(h_fail)


def test_a_warm_start_at_the_boundary_takes_two_solves_and_a_cold_one_a_few():
    calls = []
    first = grid_boundary(_threshold(0.0637, calls), 0.001, 0.3, step=0.005)
    warm = grid_boundary(_threshold(0.0637, []), 0.001, 0.3, step=0.005, start=first[0])
    assert warm[:2] == first[:2] and warm[2] == 2 and first[2] <= 8


def test_with_holes_each_start_stops_at_a_pass_fail_pair():
    lo, step = 0.0, 0.01

    def test(h):  # passes on [0, 0.1] and [0.2, 0.25]: not monotone
        ok = h <= 0.1 + 1e-12 or 0.2 - 1e-12 <= h <= 0.25 + 1e-12
        return (1.0 if ok else -1.0), ("sol" if ok else None)

    for start in (None, 0.05, 0.22, 0.4):
        h, found, _, h_fail = grid_boundary(test, lo, 0.5, step=step, start=start)
        assert found == "sol" and test(h)[1] is not None and test(h_fail)[1] is None
        assert h_fail == pytest.approx(h + step)


def test_failures_down_to_h_min_and_bad_starts_are_reported():
    fails = lambda h: (-1.0, None)  # noqa: E731
    with pytest.raises(InfeasibleDesign, match="h_min"):
        grid_boundary(fails, 0.01, 0.3, step=0.01)
    with pytest.raises(InfeasibleDesign, match="h_min"):
        grid_boundary(fails, 0.01, 0.3, step=0.01, start=0.2)
    with pytest.raises(InvalidInput, match="start"):
        grid_boundary(_threshold(0.1, []), 0.01, 0.3, step=0.01, start=float("nan"))
    with pytest.raises(InvalidInput, match="tol"):
        grid_boundary(_threshold(0.1, []), 0.01, 0.3, step=0.0)


def test_search_returns_a_tested_point_and_both_splits_agree():
    seen = []

    def test(h):
        seen.append(h)
        t = 0.3 - h
        return t, (h if t > 0 else None)

    for split in ("margin", "midpoint"):
        seen.clear()
        h, found, tests = largest_feasible(test, 0.1, 1.0, tol=1e-3, split=split)
        assert h in seen and found == h and 0.3 - 1e-3 <= h < 0.3 and tests == len(seen)
    with pytest.raises(InfeasibleDesign, match="h_min") as info:
        largest_feasible(test, 0.5, 1.0, tol=1e-3)
    assert info.value.case == "Lemma 9"
    with pytest.raises(InfeasibleDesign, match="Lemma 8"):
        largest_feasible(test, 0.5, 1.0, tol=1e-3, name="Lemma 8")
    with pytest.raises(InvalidInput, match="split"):
        largest_feasible(test, 0.1, 1.0, tol=1e-3, split="golden")
