"""The kernels of (31), (35) and (37) against their matrix form (the numpy methods, the MPC's pieces)."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.methods.interval._controller import feedback_law
from ccbook.methods.interval._kernels import feedback_gains, feedback_input, sampled_step, velocity
from ccbook.sim._controllers import quadratic
from ccbook.sim._kernels import python


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def setup(case):
    params = case.parse({})
    return params, case.sampled(params), case.design(params)


def points(rng, count, scale=4.0):
    """Random predictor states (both signs in every entry) and inputs beyond u_max."""
    return rng.normal(scale=scale, size=(count, 4)), rng.normal(scale=5.0, size=(count, 1))


@pytest.mark.parametrize("compiled", [False, True])
def test_velocity_and_sampled_step_are_the_matrix_form(setup, rng, compiled):
    _, sampled, _ = setup
    run = (lambda f: f) if compiled else python
    ip = sampled.ip
    c, out = np.empty(4), np.empty(4)
    Z, U = points(rng, 300)
    for z, u in zip(Z, U):
        run(velocity)(ip.kernel, z, u, c)
        np.testing.assert_allclose(c, ip.velocity(z, u), rtol=1e-13, atol=1e-13)
        run(sampled_step)(sampled.kernel, z, u, out)
        np.testing.assert_allclose(out, sampled.step(z, u), rtol=1e-13, atol=1e-13)
        F, H, e, _ = sampled.affine_piece(*sampled.pattern(z, u))  # the MPC's piece of (35) at (z, u)
        np.testing.assert_allclose(out, F @ z + H @ u + e, rtol=1e-11, atol=1e-11)


@pytest.mark.parametrize("form", ["valid", "dissipation", "thesis"])
def test_feedback_kernel_is_the_feedback_law(case, rng, form):
    params = case.parse({"form": form})
    design, sampled = case.design(params), case.sampled(params)
    gains, u = feedback_gains(design), np.empty(1)
    if form != "valid":
        assert np.abs(design.matrices["S1"]).max() > 0.1  # the fixed point of (37) is exercised
    Z, _ = points(rng, 200, scale=2.0)
    for z in Z:
        feedback_input(gains, sampled.kernel, z, u)
        np.testing.assert_allclose(u, feedback_law(design, sampled, z), rtol=1e-12, atol=1e-12)
        assert quadratic(design.matrices["R"], z) == pytest.approx(z @ design.matrices["R"] @ z, rel=1e-14)
