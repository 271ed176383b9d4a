"""The compiled ISM law step (methods/ism/law_kernel.py) against the reference IsmController."""

import math

import numpy as np

from ccbook.methods.ism.law_kernel import ism_coefficients, ism_start, ism_step, norm


def test_norm_is_bit_for_bit_math_hypot():
    rng = np.random.default_rng(5)
    Z = rng.uniform(-3, 3, (20000, 3)) * 10.0 ** rng.uniform(-4, 4, (20000, 3))
    fast = np.array([norm(z) for z in Z])
    exact = np.array([math.hypot(*z) for z in Z])
    np.testing.assert_array_equal(fast, exact)
    assert np.any(np.sqrt(np.sum(Z**2, axis=1)) != exact)  # why: the plain formula differs in the last bit
    for z in ((0.0, 0.0, 0.0), (1e-310, -3e-311, 0.0), (math.inf, 1.0, math.nan), (math.nan, 1.0, 2.0)):
        assert np.array_equal(norm(np.array(z)), math.hypot(*z), equal_nan=True)


def test_one_step_is_the_reference_controller_bit_for_bit():
    from ccbook.cases import get_case
    from ccbook.methods.ism.law import IsmController

    case = get_case("omr")
    params = case.parse({})
    design = case.design(params)
    rng = np.random.default_rng(2)
    for mode in ("ism", "ism-continuous", "linear"):
        args = case.law_arguments(design, params, mode, "theta")
        law, coef = IsmController(**args), ism_coefficients(**args)
        Z = rng.uniform(-2, 2, (50, 3))
        gz0, integral = ism_start(Z[0], coef), 0.0
        for z in Z:
            u, s, u0, ui, integral = ism_step(z, coef, gz0, integral)
            assert (u,) == law(0.0, tuple(z))
            assert {"s": s, "u_0": u0, "u_I": ui} == law.signals
