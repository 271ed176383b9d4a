"""The "your own plant" exercises (02 ex 5, 03 ex 5, 05 own): property-tested checkers on the DC motor."""

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.studies._feasibility import smallest
from ccbook.teaching.exercises import NOT_ATTEMPTED, own_plant


def threshold(method, lo=0.05, hi=6.0):
    """The smallest certified u_max in [lo, hi], to 1e-3 (bisection)."""
    return smallest(own_plant.motor(method), {}, "u_max", lo, hi, tol=1e-3, retries=2)


@pytest.mark.parametrize("method", sorted(own_plant.SETTINGS))
def test_the_threshold_passes_and_others_fail(method):
    u = threshold(method)
    right = own_plant.smallest_u_max(method, u)
    assert right, right.message
    high, low = own_plant.smallest_u_max(method, 1.2 * u), own_plant.smallest_u_max(method, 0.8 * u)
    assert not high and "smaller" in high.message
    assert not low and "larger" in low.message


@pytest.mark.parametrize("method", sorted(own_plant.SETTINGS))
def test_unanswered_and_out_of_range(method):
    assert own_plant.smallest_u_max(method, None).message == NOT_ATTEMPTED
    for bad in (100.0, -1.0, "a lot", float("nan")):
        fb = own_plant.smallest_u_max(method, bad)
        assert not fb and "must" in fb.message


def test_unknown_method():
    assert not own_plant.smallest_u_max("pid", 1.0)
    with pytest.raises(InvalidInput):
        own_plant.motor("pid")


def test_the_motor_is_a_physical_dc_motor():
    tau, k = 0.5, 0.5
    np.testing.assert_allclose(own_plant.MOTOR["A"], [[0.0, 1.0], [0.0, -1.0 / tau]])
    np.testing.assert_allclose(own_plant.MOTOR["B"], [[0.0], [k / tau]])
