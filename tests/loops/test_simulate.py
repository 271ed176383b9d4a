"""One place chooses the compiled loop; it gives what the plain-Python engine gives for the same objects."""

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.limits import MAX_STEPS
from ccbook.loops import compiled_path, simulate
from ccbook.methods.ism._law import IsmController, IsmGain, extended_system
from ccbook.sim import _engine as engine
from ccbook.sim._controllers import Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._disturbances import Constant, Sinusoid
from ccbook.sim.plants import LinearPlant, Pendulum


def _pendulum_ism(mode="ism"):
    plant = Pendulum(delta_p=0.15, r=0.17, u_max=6.0)
    A, B, C = plant.linearization()
    Abar, Bbar, F = extended_system(A, B, C)
    G = Bbar.T
    gain = IsmGain.from_bounds(0.1, 4.0, 0.17, G=G, Bbar=Bbar)
    law = IsmController(
        [[-30.0, -8.0, 12.0]], G, Abar, Bbar=Bbar, F=F, r=0.17, u0max=3.0, gain=gain, dt=1e-3, mode=mode
    )
    return plant, law


def _same(a, b):
    for name in ("t", "x", "u", "w", "updates"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert set(a.signals) == set(b.signals)
    for key in a.signals:
        assert np.array_equal(a.signals[key], b.signals[key]), key
    assert a.diverged == b.diverged


@pytest.mark.parametrize("mode", ["ism", "ism-continuous", "linear"])
def test_the_compiled_pendulum_is_the_engine_pendulum(mode):
    plant, law = _pendulum_ism(mode)
    w = Sinusoid(2.0, 2.0, 2.0)
    kw = dict(t_final=2.0, dt=1e-3, disturbance=w)
    assert compiled_path(plant, law, w)
    _same(
        simulate(plant, law, (-0.26, 0.84, 0.0), **kw), engine.simulate(plant, law, (-0.26, 0.84, 0.0), **kw)
    )


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_held_and_saturated_laws_and_rk4(method):
    plant = LinearPlant([[0.0, 1.0], [1.0, -0.2]], [[0.0], [1.0]], [[0.0], [1.0]], u_max=1.0)
    for law in (SaturatedLinear([[-3.0, -2.0]], 0.8), SampleAndHold(Linear([[-3.0, -2.0]]), 0.05)):
        kw = dict(t_final=3.0, dt=1e-3, disturbance=Constant([0.1]), method=method)
        _same(simulate(plant, law, (0.5, 0.0), **kw), engine.simulate(plant, law, (0.5, 0.0), **kw))


def test_a_plain_controller_runs_through_the_engine():
    plant = LinearPlant([[0.0]], [[1.0]])

    class Half:
        def reset(self):
            pass

        def __call__(self, t, x):
            return (-0.5 * x[0],)

    assert not compiled_path(plant, Half())
    traj = simulate(plant, Half(), (1.0,), t_final=1.0, dt=1e-3)
    assert traj.x[-1, 0] == pytest.approx((1 - 0.5e-3) ** 1000)


def test_divergence_stops_where_the_engine_stops():
    plant = LinearPlant([[3.0]], [[1.0]])
    law = Linear([[0.0]])
    a = simulate(plant, law, (1.0,), t_final=10.0, dt=1e-2)
    b = engine.simulate(plant, law, (1.0,), t_final=10.0, dt=1e-2)
    assert a.diverged and b.diverged and a.x.shape == b.x.shape
    _same(a, b)


def test_bad_input_before_any_step():
    plant = LinearPlant([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]])
    with pytest.raises(InvalidInput, match="x0"):
        simulate(plant, Linear([[1.0, 1.0]]), (1.0,), t_final=1.0)
    with pytest.raises(InvalidInput, match="controller"):
        simulate(plant, Linear([[1.0, 1.0], [0.0, 1.0]]), (1.0, 0.0), t_final=1.0)
    with pytest.raises(InvalidInput, match="disturbance"):
        simulate(plant, Linear([[1.0, 1.0]]), (1.0, 0.0), t_final=1.0, disturbance=Constant([1.0]))
    with pytest.raises(InvalidInput, match="steps"):
        simulate(plant, Linear([[1.0, 1.0]]), (1.0, 0.0), t_final=1.0, dt=1.0 / (MAX_STEPS + 10))
    with pytest.raises(InvalidInput, match="method"):
        simulate(plant, Linear([[1.0, 1.0]]), (1.0, 0.0), t_final=1.0, method="heun")


_PLAIN = """
import numpy as np
from ccbook import get_case
traj, _ = get_case("{name}").simulate({{"t_final": 0.1}})
np.save("{out}", traj.x)
"""


_NAMES = ("pendulum", "umr-et")  # the ISM law (14) and a law of laws around a trigger


@pytest.fixture(scope="module")
def compiled_runs():
    """The compiled runs (module scope: first imports of the libraries happen outside the state guard)."""
    from ccbook import get_case

    return {name: get_case(name).simulate({"t_final": 0.1})[0].x for name in _NAMES}


@pytest.mark.parametrize("name", _NAMES)
def test_the_workbook_runs_as_plain_python_without_numba(name, compiled_runs, tmp_path):
    import os
    import subprocess
    import sys

    out = tmp_path / "x.npy"
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    subprocess.run(
        [sys.executable, "-c", _PLAIN.format(name=name, out=out)], env=env, check=True, timeout=300
    )
    np.testing.assert_allclose(np.load(out), compiled_runs[name], rtol=0, atol=1e-12)
