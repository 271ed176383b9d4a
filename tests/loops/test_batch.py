"""The batch loop of the falsification harness steps the same kernels as a single run."""

import numpy as np
import pytest

from ccbook.loops._batch import Attack, Loop, attack
from ccbook.loops._compiled import Horizon, Sizes
from ccbook.loops._monitors import ellipsoid_monitor
from ccbook.loops._simulate import simulate
from ccbook.sim._controllers import SaturatedLinear
from ccbook.sim._disturbances import Constant
from ccbook.sim._kernels import PythonPlant
from ccbook.sim.plants import LinearPlant

A, B, D = np.array([[0.0, 1.0], [-1.0, -0.5]]), np.array([[0.0], [1.0]]), np.array([[0.0], [1.0]])
R = np.array([[2.0, 0.3], [0.3, 1.0]])


def _table(X0, kind, sign=1.0, bound=0.2):
    runs = X0.shape[0]
    switch = np.cumsum(np.full((runs, 1, 64), 0.25), axis=2)
    signs, sines = np.full((runs, 1), sign), (np.full((runs, 1), 3.0), np.zeros((runs, 1)))
    kinds = np.full(runs, kind, np.int64)
    plant, start = np.zeros(runs, np.int64), np.zeros(runs)
    return Attack(X0, plant, kinds, signs, switch, *sines, np.array([bound]), np.zeros(1), start)


def _run(X0, kind, plants, *, sign=1.0, compiled=True, steps=2000, substeps=1):
    law = SaturatedLinear([[-1.0, -1.0]], 0.5)
    mon = ellipsoid_monitor(R, np.array([[1.0, 0.0]]), [0.5], D)
    horizon = Horizon(steps, 1e-3, substeps, substeps > 1)
    loop = Loop(plants, law.kernel, mon)
    return attack(loop, _table(X0, kind, sign), horizon, Sizes(1, 1, 0, 0, 0), compiled=compiled)


def test_a_constant_disturbance_run_is_the_single_run():
    plant = LinearPlant(A, B, D, u_max=1.0)
    X0 = np.array([[0.4, -0.2], [0.1, 0.3]])
    out = _run(X0, 1, (plant.kernel,), sign=-1.0)
    for row in range(2):
        traj = simulate(
            plant,
            SaturatedLinear([[-1.0, -1.0]], 0.5),
            X0[row],
            t_final=2.0,
            dt=1e-3,
            disturbance=Constant([-0.2]),
        )
        levels = np.einsum("ij,jk,ik->i", traj.x, R, traj.x)
        assert out.level[row] == pytest.approx(levels.max(), rel=1e-14)
        assert out.peak[row] == pytest.approx(traj.t[np.argmax(levels)])
        assert out.constraint[row] == traj.x[:, 0].max()
        assert out.input[row] == pytest.approx(np.abs(traj.u).max() / 0.5)
    assert not out.diverged.any() and np.allclose(out.gap, 1e-3)  # the law sends at every step


def test_the_python_loop_is_the_compiled_loop_and_rk4_converges():
    plant = LinearPlant(A, B, D, u_max=1.0)
    X0 = np.array([[0.4, -0.2], [0.1, 0.3], [-0.3, 0.0]])
    for kind in range(5):
        fast = _run(X0, kind, (plant.kernel,))
        slow = _run(X0, kind, (PythonPlant(plant),), compiled=False)
        assert np.array_equal(fast.level, slow.level) and np.array_equal(fast.constraint, slow.constraint)
    euler, rk4 = _run(X0, 4, (plant.kernel,)), _run(X0, 4, (plant.kernel,), substeps=10)
    assert np.allclose(euler.level, rk4.level, rtol=1e-2)


def test_the_greedy_disturbance_raises_the_level_fastest():
    plant = LinearPlant(A, B, D, u_max=1.0)
    X0 = np.array([[0.3, 0.1]])
    levels = {kind: _run(X0, kind, (plant.kernel,), steps=500).level[0] for kind in (0, 1, 3)}
    assert levels[3] >= max(levels[0], levels[1]) - 1e-12


def test_a_run_that_blows_up_is_marked_and_stops():
    plant = LinearPlant([[5.0, 0.0], [0.0, 5.0]], B, D)
    out = _run(np.array([[1.0, 1.0]]), 0, (plant.kernel,), steps=20000)
    assert out.diverged[0] and np.isfinite(out.level[0])
