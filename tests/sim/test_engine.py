"""The simulation engine against exact solutions, and its metrics."""

import numpy as np
import pytest
from scipy.linalg import expm

from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.sim._controllers import Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._disturbances import Constant, RandomPiecewise, Sinusoid, WorstCase, Zero
from ccbook.sim._engine import metrics, simulate
from ccbook.sim.plants import LinearPlant

A = np.array([[0.0, 1.0], [-2.0, -0.5]])
B = np.array([[0.0], [1.0]])


def test_linear_plant_matches_matrix_product(rng):
    D = rng.normal(size=(2, 2))
    plant = LinearPlant(A, B, D, u_max=0.5)
    for _ in range(20):
        x, u, w = tuple(rng.normal(size=2)), tuple(rng.normal(size=1)), tuple(rng.normal(size=2))
        expect = A @ x + B @ np.clip(u, -0.5, 0.5) + D @ w
        np.testing.assert_allclose(plant(0.0, x, u, w), expect, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("method, dt, tol", [("euler", 1e-3, 5e-3), ("rk4", 1e-2, 1e-8)])
def test_free_response_against_the_matrix_exponential(method, dt, tol):
    traj = simulate(LinearPlant(A, B), Linear([[0.0, 0.0]]), [1.0, 0.0], t_final=5.0, dt=dt, method=method)
    exact = np.array([expm(A * t) @ [1.0, 0.0] for t in traj.t])
    assert np.max(np.abs(traj.x - exact)) < tol
    assert traj.x.shape == (traj.t.size, 2) and traj.u.shape == (traj.t.size, 1)


def test_euler_order_and_rk4_order():
    errs = {}
    for method in ("euler", "rk4"):
        e = []
        for dt in (0.02, 0.01):
            traj = simulate(
                LinearPlant(A, B), Linear([[0.0, 0.0]]), [1.0, 0.0], t_final=2.0, dt=dt, method=method
            )
            e.append(np.max(np.abs(traj.x[-1] - expm(2.0 * A) @ [1.0, 0.0])))
        errs[method] = e[0] / e[1]
    assert 1.8 < errs["euler"] < 2.2 and 14 < errs["rk4"] < 18


def test_constant_disturbance_steady_state():
    plant = LinearPlant(A, B, D=B)
    traj = simulate(
        plant,
        Linear([[0.0, 0.0]]),
        [0.0, 0.0],
        t_final=100.0,
        dt=1e-2,
        disturbance=Constant([1.0]),
        method="rk4",
    )
    np.testing.assert_allclose(traj.x[-1], -np.linalg.solve(A, B @ [1.0]), atol=1e-6)
    np.testing.assert_array_equal(traj.w[:, 0], 1.0)


def test_sampled_updates_and_metrics():
    plant = LinearPlant(A, B, u_max=1.0)
    law = SampleAndHold(SaturatedLinear([[-1.0, -1.0]], 1.0), 0.1)
    traj = simulate(plant, law, [1.5, 0.0], t_final=2.0)
    assert traj.updates.size == 20
    m = metrics(traj, Polytope.box([1.0, 5.0]), 1.0)
    assert m["updates"] == 20 and m["min_inter_update"] == pytest.approx(0.1)
    assert m["max_constraint"] == pytest.approx(1.5)  # starts outside |x1| <= 1
    assert m["max_abs_u"][0] <= 1.0
    u_steps = np.flatnonzero(np.diff(traj.u[:, 0]) != 0) + 1
    assert set(np.round(traj.t[u_steps], 9)) <= set(np.round(traj.updates, 9))


def test_divergence_stops_the_run():
    traj = simulate(
        LinearPlant(np.array([[5.0]]), np.zeros((1, 1))), Linear([[0.0]]), [1.0], t_final=100.0, dt=1e-2
    )
    assert traj.diverged and traj.t[-1] < 100.0


def test_disturbance_signals(rng):
    s = Sinusoid(2.0, 2.0, bias=2.0)
    assert s(np.pi / 4, ()) == pytest.approx((4.0,)) and s.bound[0] == 4.0
    wc = WorstCase([[1.0, -1.0]], 0.3)
    assert wc(0.0, (1.0, 0.0)) == (0.3,) and wc(0.0, (0.0, 1.0)) == (-0.3,)
    rp = RandomPiecewise([0.5, 1.0], 0.1, rng, t_final=1.0)
    vals = np.array([rp(t, ()) for t in np.linspace(0, 1, 101)])
    assert np.all(np.abs(vals) <= [0.5, 1.0])
    assert Zero(2)(0.0, ()) == (0.0, 0.0)
    with pytest.raises(InvalidInput):
        RandomPiecewise([1.0], 0.1, rng, t_final=1.0, lower=[2.0])
    with pytest.raises(InvalidInput):
        Sinusoid([1.0, 2.0], [1.0, 2.0, 3.0])


def test_bad_simulation_input():
    plant = LinearPlant(A, B)
    with pytest.raises(InvalidInput, match="x0"):
        simulate(plant, Linear([[0.0, 0.0]]), [1.0, 0.0, 0.0], t_final=1.0)
    with pytest.raises(InvalidInput, match="dt"):
        simulate(plant, Linear([[0.0, 0.0]]), [1.0, 0.0], t_final=1.0, dt=0.0)
    with pytest.raises(InvalidInput, match="method"):
        simulate(plant, Linear([[0.0, 0.0]]), [1.0, 0.0], t_final=1.0, method="midpoint")
    with pytest.raises(InvalidInput, match="B"):
        LinearPlant(A, np.ones((3, 1)))
