"""The kernel protocol: one function per model, called the same way from Python and compiled code."""

import numba
import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.methods.ism._law import IsmController, IsmGain, extended_system, norm
from ccbook.sim import _kernels as kernels
from ccbook.sim._controllers import Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._disturbances import Constant, RandomPiecewise, Sinusoid, WorstCase, Zero
from ccbook.sim.plants import EtExamplePlant, LinearPlant, Pendulum


@numba.njit
def _compiled_rhs(plant, t, x, u, w):
    dx = np.empty(x.shape[0])
    kernels.rhs(plant, t, x, u, w, dx)
    return dx


@numba.njit
def _compiled_value(dist, t, x, q):
    w = np.empty(q)
    kernels.value(dist, t, x, w)
    return w


@numba.njit
def _compiled_steps(law, state, ts, x, p, m):
    kernels.reset(law, state)
    u, sig = np.empty(p), np.empty(m)
    out = np.empty((ts.shape[0], p))
    for k in range(ts.shape[0]):
        kernels.step(law, state, ts[k], x, u, sig)
        for i in range(p):
            out[k, i] = u[i]
    return out


PLANTS = [
    Pendulum(delta_p=-0.2, r=0.1, D=(0.3, 1.0)),
    LinearPlant([[0.0, 1.0], [-2.0, -0.5]], [[0.0], [1.0]], [[1.0], [0.5]], u_max=0.7, c=[0.1, -0.2]),
    EtExamplePlant(),
]


@pytest.mark.parametrize("plant", PLANTS, ids=lambda p: type(p).__name__)
def test_a_plant_is_one_function_in_python_and_compiled(plant):
    rng = np.random.default_rng(1)
    for _ in range(20):
        x, u, w = rng.normal(size=plant.n), rng.normal(size=plant.p) * 3, rng.normal(size=plant.q)
        python = np.array(plant(0.3, tuple(x), tuple(u), tuple(w)))
        assert np.array_equal(python, _compiled_rhs(plant.kernel, 0.3, x, u, w))


def test_the_pendulum_kernel_is_equation_26():
    p = Pendulum(delta_p=0.1, r=0.2, u_max=2.0, D=(0.5, 1.0))
    z, u, w = (0.4, -0.3, 1.0), (5.0,), (0.7,)
    dx = p(0.0, z, u, w)
    expected = (-0.3 + 0.5 * 0.7, 2.0 / p.J - (p.c + 0.1) * np.sin(0.4) + 0.7, 0.2 - 0.4)
    assert dx == pytest.approx(expected, rel=1e-15)


def test_the_linear_kernel_saturates_and_adds_the_constant():
    plant = LinearPlant([[1.0, 2.0], [3.0, 4.0]], [[1.0], [0.0]], u_max=0.5, c=[1.0, -1.0])
    assert plant(0.0, (1.0, 1.0), (3.0,), ()) == (3.0 + 0.5 + 1.0, 7.0 - 1.0)
    ideal = LinearPlant([[0.0]], [[1.0]])
    assert ideal(0.0, (0.0,), (1e9,), ()) == (1e9,)


@pytest.mark.parametrize(
    "dist",
    [
        Zero(2),
        Constant([0.3, -0.1]),
        Sinusoid([2.0, 1.0], [2.0, 5.0], [2.0, 0.0], phase=[0.0, 1.0]),
        WorstCase([[1.0, -2.0, 0.0], [0.0, 0.0, 1.0]], [0.5, 0.2]),
        RandomPiecewise([1.0, 2.0], 0.3, np.random.default_rng(0), t_final=5.0),
    ],
    ids=lambda d: type(d).__name__,
)
def test_a_disturbance_is_one_function_in_python_and_compiled(dist):
    x = np.array([0.3, 0.2, -0.1])
    for t in (0.0, 0.4, 1.7, 4.9):
        assert np.array_equal(np.array(dist(t, tuple(x))), _compiled_value(dist.kernel, t, x, dist.q))


def _ism(mode):
    A, B, C = np.array([[0.0, 1.0], [-6.9, 0.0]]), np.array([[0.0], [2.0]]), np.array([[1.0, 0.0]])
    Abar, Bbar, F = extended_system(A, B, C)
    G = Bbar.T
    gain = IsmGain.from_bounds(0.1, 2.0, 0.3, G=G, Bbar=Bbar)
    K = [[-3.0, -1.0, 0.5]]
    return IsmController(K, G, Abar, Bbar=Bbar, F=F, r=0.1, u0max=4.0, gain=gain, dt=1e-3, mode=mode)


@pytest.mark.parametrize(
    "law",
    [
        Linear([[1.0, -2.0, 0.5]]),
        SaturatedLinear([[10.0, -2.0, 0.5]], 1.5),
        SampleAndHold(SaturatedLinear([[10.0, -2.0, 0.5]], 1.5), 0.25),
        _ism("ism"),
        _ism("ism-continuous"),
        _ism("linear"),
    ],
    ids=lambda law: f"{type(law).__name__}-{getattr(law, 'mode', '')}",
)
def test_a_law_is_one_function_in_python_and_compiled(law):
    x = np.array([0.3, -0.2, 0.1])
    ts = np.arange(40) * 0.05
    law.reset()
    python = np.array([law(t, tuple(x)) for t in ts])
    state = np.zeros(law.state_size)
    assert np.array_equal(python, _compiled_steps(law.kernel, state, ts, x, law.p, len(law.signal_names)))


def test_the_ism_law_is_the_law_14():
    law = _ism("ism")
    law.reset()
    z = (0.2, -0.1, 0.05)
    u = law(0.0, z)[0]
    k = law.kernel
    v = float(np.dot(k.K, z))
    rho = k.alpha + k.w_bar + k.c * float(np.linalg.norm(z))
    # at t = 0, s = 0: u_I = 0 and u = σ(Kz)
    assert u == pytest.approx(min(max(v, -k.u0max), k.u0max)) and law.signals["s"] == 0.0
    law(1e-3, (0.3, -0.1, 0.05))
    assert abs(law.signals["u_I"]) == pytest.approx(
        rho + k.c * (np.linalg.norm((0.3, -0.1, 0.05)) - np.linalg.norm(z))
    )
    assert norm(np.array([3.0, 4.0])) == 5.0


def test_a_law_around_a_plain_controller_runs_in_python_only():
    class Plain:
        p = 1

        def reset(self):
            self.calls = 0

        def __call__(self, t, x):
            self.calls += 1
            return (float(self.calls),)

    law = SampleAndHold(Plain(), 0.1)
    assert not kernels.compiled(law) and kernels.compiled(SampleAndHold(Linear([[1.0]]), 0.1))
    law.reset()
    values = [law(k * 0.01, (0.0,))[0] for k in range(35)]
    assert values[:10] == [1.0] * 10 and values[10] == 2.0 and law.inner.calls == 4
    with pytest.raises(InvalidInput, match="p"):
        SampleAndHold(
            type("NoSize", (), {"reset": lambda s: None, "__call__": lambda s, t, x: (0.0,)})(), 0.1
        )


def test_twin_helpers_run_in_both_worlds():
    @kernels.twin
    def double_rhs(plant, t, x, u, w, dx):
        kernels.rhs(plant, t, x, u, w, dx)
        for i in range(dx.shape[0]):
            dx[i] *= 2.0

    @numba.njit
    def use(plant, x, u, w):
        dx = np.empty(x.shape[0])
        double_rhs(plant, 0.0, x, u, w, dx)
        return dx

    plant = PLANTS[0]
    x, u, w = np.array([0.1, 0.2, 0.3]), np.array([1.0]), np.array([0.5])
    dx = np.empty(3)
    double_rhs(plant.kernel, 0.0, x, u, w, dx)
    assert np.array_equal(dx, use(plant.kernel, x, u, w))
    assert np.array_equal(dx, 2.0 * np.array(plant(0.0, tuple(x), tuple(u), tuple(w))))


def test_the_stamp_covers_every_kernel_module():
    stamp = kernels.kernel_stamp()
    assert len(stamp) == 64 and stamp == kernels.kernel_stamp()
    from pathlib import Path

    root = Path(kernels.__file__).resolve().parents[1]
    marked = [p for p in root.rglob("*.py") if kernels.MARKER in p.read_text()]
    names = {p.relative_to(root).as_posix() for p in marked}
    assert {"sim/plants/_pendulum.py", "methods/ism/_law.py", "sim/_controllers.py"} <= names


def _misnamed_rhs(plant, t, e, u, w, de):
    de[0] = e[0]


def test_a_kernel_with_other_argument_names_is_refused_by_name():
    from typing import NamedTuple

    class Misnamed(NamedTuple):
        gain: float
        rhs = numba.njit(_misnamed_rhs)

    with pytest.raises(numba.core.errors.TypingError, match=r"protocol's rhs takes \('plant', 't', 'x'"):
        _compiled_rhs(Misnamed(1.0), 0.0, np.zeros(1), np.zeros(1), np.zeros(1))
