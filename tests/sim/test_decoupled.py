"""Decoupled: a law of laws on consecutive blocks of the state, compiled and in plain Python alike."""

from typing import NamedTuple

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InvalidInput
from ccbook.loops import compiled_path, simulate
from ccbook.sim import _engine as engine
from ccbook.sim._controllers import Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._decoupled import Decoupled, DecoupledLaw
from ccbook.sim._kernels import KernelLaw
from ccbook.sim.plants import LinearPlant

_A = np.array([[0.0, 1.0, 0.0, 0.0], [-2.0, -0.5, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, -1.0, -0.3]])
_B = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])


def _holds():
    """Two holds of a gain, of one kernel type, with periods 0.05 and 0.03."""
    return [SampleAndHold(Linear([[-1.0, -0.8]]), 0.05), SampleAndHold(Linear([[-0.5, -1.2]]), 0.03)]


def test_each_part_sees_its_block_and_sends_its_input():
    law = Decoupled(_holds(), (2, 2), ("a", "b"))
    assert isinstance(law.kernel, DecoupledLaw) and law.p == 2 and law.state_size == 2 + 2
    assert law.compiled and law.kernel.blocks == (0, 2, 4) and law.kernel.states == (0, 2, 4)
    u = law(0.0, (1.0, -2.0, 0.5, 0.25))
    assert u == (-1.0 + 1.6, -0.25 - 0.3) and law.updated
    assert law(0.01, (9.0, 9.0, 9.0, 9.0)) == u and not law.updated  # both hold until their next instant
    assert law(0.03, (1.0, 1.0, 1.0, 1.0)) == (u[0], -1.7) and law.updated  # the second part samples


def test_the_compiled_run_equals_the_engine_and_sends_at_every_part_s_instants():
    plant = LinearPlant(_A, _B)
    law = Decoupled(_holds(), (2, 2), ("a", "b"))
    assert compiled_path(plant, law)
    x0 = [1.0, 0.0, -0.5, 0.2]
    fast = simulate(plant, law, x0, t_final=0.3, dt=1e-3)
    ref = engine.simulate(plant, law, x0, t_final=0.3, dt=1e-3)
    np.testing.assert_array_equal(fast.x, ref.x)
    np.testing.assert_array_equal(fast.u, ref.u)
    np.testing.assert_array_equal(fast.updates, ref.updates)
    instants = sorted({round(k * h, 9) for h in (0.05, 0.03) for k in range(11) if k * h < 0.3 - 1e-9})
    np.testing.assert_allclose(fast.updates, instants, atol=1e-12)


def test_laws_of_several_kernel_types_or_many_parts_run():
    """Parts of different kernel types run in plain Python; four parts of one type compiled."""
    mixed = Decoupled([SaturatedLinear([[-1.0, -0.8]], 0.6), *_holds()[1:]], (2, 2), ("a", "b"))
    assert not mixed.compiled and not compiled_path(LinearPlant(_A, _B), mixed)
    traj = simulate(LinearPlant(_A, _B), mixed, [1.0, 0.0, -0.5, 0.2], t_final=0.1, dt=1e-3)
    np.testing.assert_allclose(traj.u[:-1, 0], np.clip(-traj.x[:-1, 0] - 0.8 * traj.x[:-1, 1], -0.6, 0.6))
    four = Decoupled([Linear([[-float(j + 1)]]) for j in range(4)], (1, 1, 1, 1), "abcd")
    plant = LinearPlant(-np.eye(4), np.eye(4))
    fast = simulate(plant, four, np.ones(4), t_final=0.5, dt=1e-3)
    np.testing.assert_array_equal(fast.x, engine.simulate(plant, four, np.ones(4), t_final=0.5, dt=1e-3).x)
    np.testing.assert_allclose(fast.x[-1], (1.0 - 1e-3 * np.arange(2, 6)) ** 500, rtol=1e-12)


def test_signals_are_named_after_their_part():
    case = get_case("pendulum")
    params = case.parse({})
    ism = case.controller(case.design(params), params, "ism")
    law = Decoupled([ism, Linear([[0.0, -1.0]])], (3, 2), ("p", "q"))
    assert law.signal_names == ("s[p]", "u_0[p]", "u_I[p]") and law.state_size == ism.state_size
    law(0.0, (0.1, 0.0, 0.0, 1.0, 2.0))
    assert law.signals["u_0[p]"] == pytest.approx(float(np.dot(ism.kernel.K, [0.1, 0.0, 0.0])))


def test_a_controller_of_the_readers_own_runs_in_plain_python():
    class Half:
        p = 1

        def reset(self):
            pass

        def __call__(self, t, x):
            return (-0.5 * x[0],)

    plant = LinearPlant(_A, _B)
    law = Decoupled([SaturatedLinear([[-1.0, -0.8]], 0.6), Half()], (2, 2), ("a", "b"))
    assert not law.compiled and not compiled_path(plant, law)
    traj = simulate(plant, law, [1.0, 0.0, -0.5, 0.2], t_final=0.1, dt=1e-3)
    np.testing.assert_allclose(traj.u[:-1, 1], -0.5 * traj.x[:-1, 2], rtol=1e-15)


def _reset(law, state):
    pass


def _restart(law, state, t, x):
    return False


def _step(law, state, t, x, u, sig):
    u[0] = 0.0
    return True


class _Jumping(NamedTuple):
    reset = _reset
    step = _step
    jump = _restart


class _JumpLaw(KernelLaw):
    p = 1

    def __init__(self):
        self.kernel = _Jumping()
        self.reset()


def test_bad_blocks_are_named():
    with pytest.raises(InvalidInput, match="sizes"):
        Decoupled(_holds(), (2,), ("a", "b"))
    with pytest.raises(InvalidInput, match="sizes"):
        Decoupled(_holds(), (2, 0), ("a", "b"))
    with pytest.raises(InvalidInput, match="sizes"):
        Decoupled([], (), ())
    with pytest.raises(InvalidInput, match="input size p"):
        Decoupled([lambda t, x: (0.0,)], (2,), ("a",))
    with pytest.raises(InvalidInput, match="restarting the plant state"):
        Decoupled([_JumpLaw(), Linear([[1.0]])], (1, 1), ("a", "b"))
