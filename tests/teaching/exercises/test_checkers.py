"""Exercise checkers: right answers pass, wrong ones fail with specific feedback."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.studies._feasibility import smallest
from ccbook.teaching.exercises import NOT_ATTEMPTED, Feedback, ch02, ch03


def test_feedback_require_prints_and_raises(capsys):
    ok, bad = Feedback("9.9", True, "fine"), Feedback("9.9", False, "because")
    assert ok.require() is ok and "correct" in capsys.readouterr().out
    with pytest.raises(AssertionError, match="because"):
        bad.require()
    assert "not yet" in bad._repr_html_()


@pytest.mark.parametrize(
    "check",
    [ch02.smallest_u_max, ch02.outside_start, ch02.projection_bound, ch03.smallest_u_max, ch03.norm_bound],
)
def test_unanswered_and_out_of_range(check):
    assert check(None).message == NOT_ATTEMPTED and not check(None)
    bad = check(np.array([1e9, 1e9]) if check is ch02.outside_start else 1e9)
    assert not bad and ("must" in bad.message or "inside" in bad.message)


def test_chapter2_thresholds_and_counterexamples():
    demo = get_case("saturation-demo")
    hi = smallest(demo, {}, "u_max", 0.05, 3.0, tol=2.95 / 2**20, need="feasible")
    assert ch02.smallest_u_max(hi)
    assert not ch02.smallest_u_max(1.2 * hi) and "smaller" in ch02.smallest_u_max(1.2 * hi).message
    assert not ch02.smallest_u_max(0.8 * hi) and "larger" in ch02.smallest_u_max(0.8 * hi).message
    assert ch02.sector_counterexample(3.0, -0.5)
    assert "lies in" in ch02.sector_counterexample(0.5, 0.0).message
    assert ch02.outside_start([-1.9, 1.0]) and not ch02.outside_start([1.9, -1.0])
    R = demo.design(demo.parse({"u_max": 1.0})).matrices["R"]
    exact = float(np.sqrt(np.ones(2) @ np.linalg.inv(R) @ np.ones(2)))
    assert ch02.projection_bound(exact) and not ch02.projection_bound(1.05 * exact)


def test_chapter3_bound_rejects_the_lambda_max_reading():
    case = get_case("pendulum")
    R = case.design(case.parse({})).matrices["R"]
    eig = np.linalg.eigvalsh(R)
    assert ch03.norm_bound(eig.min() ** -0.5)
    wrong = ch03.norm_bound(eig.max() ** -0.5)
    assert not wrong and "wrong end" in wrong.message
    assert not ch03.norm_bound(1.1 * eig.min() ** -0.5)


def test_chapter3_unmatched_disturbance():
    assert ch03.unmatched_d1(1.0)
    assert not ch03.unmatched_d1(0.0)
