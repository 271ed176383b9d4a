"""Every public constructor refuses NaN and wrong shapes with an InvalidInput naming the argument."""

import numpy as np
import pytest

from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput
from ccbook.methods.saturation import SaturationDesign
from ccbook.sim.controllers import EventTriggered, Linear, SampleAndHold, SaturatedLinear
from ccbook.sim.disturbances import Constant, RandomPiecewise, Sinusoid, WorstCase
from ccbook.sim.plants import LinearPlant

NAN2 = np.array([[1.0, np.nan], [0.0, 1.0]])
A = np.array([[0.0, 1.0], [1.0, 0.0]])
B = np.array([[0.0], [1.0]])

CASES = [
    (lambda: Ellipsoid(NAN2), "P"),
    (lambda: Ellipsoid(-np.eye(2)), "P"),
    (lambda: Ellipsoid(np.eye(2), [0.0]), "center"),
    (lambda: Polytope(np.zeros((0, 3))), "b"),
    (lambda: Polytope([[np.nan, 0.0]]), "b"),
    (lambda: Polytope.box([1.0, np.nan]), "upper"),
    (lambda: LinearPlant(NAN2, B), "A"),
    (lambda: LinearPlant(A, [[1.0, 2.0, 3.0]]), "B"),
    (lambda: LinearPlant(A, B, D=np.ones((3, 1))), "D"),
    (lambda: LinearPlant(A, B, u_max=-1.0), "u_max"),
    (lambda: Linear([[np.nan, 0.0]]), "K"),
    (lambda: SaturatedLinear([[1.0, 0.0]], np.nan), "u_max"),
    (lambda: SampleAndHold(Linear([[1.0]]), np.nan), "h"),
    (lambda: EventTriggered(Linear([[1.0]]), lambda t, x, u: True, -0.1), "h_min"),
    (lambda: Constant([np.nan]), "value"),
    (lambda: Sinusoid(np.nan, 1.0), "amplitude"),
    (lambda: WorstCase([[1.0, 0.0]], -1.0), "bound"),
    (lambda: RandomPiecewise([1.0], -1.0, np.random.default_rng(0), t_final=1.0), "hold"),
    (lambda: SaturationDesign(NAN2, B), "A"),
    (lambda: SaturationDesign(A, np.ones((2, 2, 1))), "B"),
]


@pytest.mark.parametrize("make, argument", CASES)
def test_constructor_names_the_bad_argument(make, argument):
    with pytest.raises(InvalidInput) as info:
        make()
    assert info.value.argument == argument
    assert argument in str(info.value)
