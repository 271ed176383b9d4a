"""Problem 1: the sign-region descent is exact, optimal against brute force, and keeps its constraints."""

import itertools

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InvalidInput
from ccbook.methods.interval._mpc import IntervalMPC


@pytest.fixture(scope="module")
def setup():
    case = get_case("ip-example")
    params = case.parse({})
    return case, params, case.sampled(params), case.design(params)


def starts(rng, count):
    out = [np.array([3.2, 3.2, 6.8, 6.9])]
    for _ in range(count - 1):
        lo = rng.uniform(-5.0, 4.0, 2)
        out.append(np.concatenate([lo, lo + rng.uniform(0.2, 2.0, 2)]))
    return out


@pytest.mark.parametrize("N, grid", [(1, 2001), (2, 121)])
def test_matches_a_brute_force_grid_search(setup, N, grid, rng):
    case, params, sampled, design = setup
    mpc = IntervalMPC(2, 1, case.polytope(params), N=N)
    mpc.configure(sampled, design.matrices["X1"], design.scalars["rho"])
    values = np.linspace(-3.5, 3.5, grid)
    for z0 in starts(rng, 5):
        step = mpc.solve(z0)
        best = min(
            mpc.true_cost(sampled.run(z0, np.array(u).reshape(N, 1)), np.array(u).reshape(N, 1))[0]
            for u in itertools.product(values, repeat=N)
        )
        assert step.cost <= best * (1 + 1e-7) + 1e-9
        assert step.cost >= best * (1 - 1e-3) - 1e-6  # the grid is within its resolution of the optimum


def test_the_result_is_the_true_predictor_and_respects_the_input_bound(setup, rng):
    case, params, sampled, design = setup
    mpc = IntervalMPC(2, 1, case.polytope(params), N=10, max_iter=40)
    mpc.configure(sampled, design.matrices["X1"], design.scalars["rho"])
    for z0 in starts(rng, 6):
        step = mpc.solve(z0)
        np.testing.assert_allclose(step.trajectory, sampled.run(z0, step.u), atol=1e-12)
        assert step.cost == pytest.approx(mpc.true_cost(step.trajectory, step.u)[0])
        assert np.all(np.abs(step.u) <= sampled.u_max * (1 + 1e-9))
        assert step.status in ("local optimum", "within tolerance")


@pytest.mark.parametrize("h", [0.1, 0.2, 0.3, 0.5])
def test_mpc_always_keeps_its_constraints_at_every_step(setup, h):
    case, params, _, _ = setup
    p = case.parse({"h": h, "tuning": "grid", "t_final": 4.0})
    traj, log = case.logged_run(case.design(p), p, "mpc")
    assert max(log["mpc_state_slack"]) == 0.0
    assert np.max(np.abs(traj.u)) <= p["u_max"]
    box = case.polytope(p)
    z = np.array(log["z"])
    assert np.all(box.contains(z[:, :2])) and np.all(box.contains(z[:, 2:]))


@pytest.mark.parametrize(
    "kwargs, argument",
    [
        ({"N": 0}, "N"),
        ({"N": 2.5}, "N"),
        ({"W": -np.eye(4)}, "W"),
        ({"H": np.ones((3, 3))}, "H"),
        ({"M": 0.0}, "M"),
    ],
)
def test_bad_input(setup, kwargs, argument):
    case, params, _, _ = setup
    with pytest.raises(InvalidInput) as info:
        IntervalMPC(2, 1, case.polytope(params), **kwargs)
    assert info.value.argument == argument
