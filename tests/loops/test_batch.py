"""The batch loop of the falsification harness steps the same kernels as a single run."""

import numpy as np
import pytest

from ccbook.loops.batch import Attack, attack
from ccbook.loops.monitors import ellipsoid_monitor
from ccbook.loops.simulate import simulate
from ccbook.sim.controllers import SaturatedLinear
from ccbook.sim.disturbances import Constant
from ccbook.sim.kernels import PythonPlant
from ccbook.sim.plants import LinearPlant

A, B, D = np.array([[0.0, 1.0], [-1.0, -0.5]]), np.array([[0.0], [1.0]]), np.array([[0.0], [1.0]])
R = np.array([[2.0, 0.3], [0.3, 1.0]])


def _table(runs, kind, sign=1.0, bound=0.2):
    switch = np.cumsum(np.full((runs, 1, 64), 0.25), axis=2)
    return Attack(
        np.zeros(runs, np.int64),
        np.full(runs, kind, np.int64),
        np.full((runs, 1), sign),
        switch,
        np.full((runs, 1), 3.0),
        np.zeros((runs, 1)),
        np.array([bound]),
        np.zeros(1),
    )


def _run(table, X0, plants, compiled=True, steps=2000, substeps=1):
    law = SaturatedLinear([[-1.0, -1.0]], 0.5)
    mon = ellipsoid_monitor(R, np.array([[1.0, 0.0]]), [0.5], D)
    return attack(
        plants,
        law.kernel,
        mon,
        table,
        X0,
        steps=steps,
        dt=1e-3,
        substeps=substeps,
        rk4=substeps > 1,
        sizes=(1, 1, 0, 0, 0),
        compiled=compiled,
    )


def test_a_constant_disturbance_run_is_the_single_run():
    plant = LinearPlant(A, B, D, u_max=1.0)
    X0 = np.array([[0.4, -0.2], [0.1, 0.3]])
    out = _run(_table(2, 1, sign=-1.0), X0, (plant.kernel,))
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
        table = _table(3, kind)
        fast = _run(table, X0, (plant.kernel,))
        slow = _run(table, X0, (PythonPlant(plant),), compiled=False)
        assert np.array_equal(fast.level, slow.level) and np.array_equal(fast.constraint, slow.constraint)
    euler, rk4 = _run(_table(3, 4), X0, (plant.kernel,)), _run(_table(3, 4), X0, (plant.kernel,), substeps=10)
    assert np.allclose(euler.level, rk4.level, rtol=1e-2)


def test_the_greedy_disturbance_raises_the_level_fastest():
    plant = LinearPlant(A, B, D, u_max=1.0)
    X0 = np.array([[0.3, 0.1]])
    levels = {kind: _run(_table(1, kind), X0, (plant.kernel,), steps=500).level[0] for kind in (0, 1, 3)}
    assert levels[3] >= max(levels[0], levels[1]) - 1e-12


def test_a_run_that_blows_up_is_marked_and_stops():
    plant = LinearPlant([[5.0, 0.0], [0.0, 5.0]], B, D)
    out = _run(_table(1, 0), np.array([[1.0, 1.0]]), (plant.kernel,), steps=20000)
    assert out.diverged[0] and np.isfinite(out.level[0])
