"""The unicycle model of chapters 7-8: kinematics (96), reference model (98), errors (97), (99)-(101)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ccbook.errors import InvalidInput
from ccbook.sim._controllers import Linear
from ccbook.sim._disturbances import Sinusoid
from ccbook.sim._engine import simulate
from ccbook.sim._unicycle import (
    B,
    Lemniscate,
    Sine,
    error_matrix,
    error_rates,
    inputs_from_virtual,
    pose_errors,
    pose_of_errors,
    reference_model,
    sinc,
    slip_matrix,
    tracking_errors,
    virtual_inputs,
    wrap_angle,
)
from ccbook.sim.plants._unicycle import TrackingErrorPlant, Unicycle, tracking_error_rhs, unicycle_rhs

REFS = [Lemniscate(), Sine(), Lemniscate(omega0=0.3, a=1.2, b=0.8), Sine(omega0=0.1, b=0.5, x_start=-1.0)]


def _compiled_rhs(fn, plant, t, x, u, w):
    out = np.empty(3)
    fn(plant.kernel, t, np.array(x, float), np.array(u, float), np.array(w, float), out)
    return tuple(out)


def test_compiled_kernels_are_the_formulas_96_and_99_at_random_points():
    rng = np.random.default_rng(7)
    pose, errors = Unicycle(u_max=(0.7, 3.0)), TrackingErrorPlant(0.25, -0.4, u_max=(0.7, 3.0))
    for _ in range(200):
        x, y, th, e1, e2, e3 = rng.uniform(-3, 3, 6)
        v, om, tau1, tau2 = rng.uniform(-5, 5, 4)
        d1, d2 = rng.uniform(-0.9, 0.9, 2)
        sv, som = min(max(v, -0.7), 0.7), min(max(om, -3.0), 3.0)
        expect = ((1 + d2) * sv * math.cos(th), (1 + d2) * sv * math.sin(th), (1 + d1) * som)
        got = _compiled_rhs(unicycle_rhs, pose, 0.0, (x, y, th), (v, om), (d1, d2))
        assert got == pytest.approx(expect, abs=1e-14)
        assert pose(0.0, (x, y, th), (v, om), (d1, d2)) == got  # the engine runs the same kernel
        wv = min(max(0.25 * math.cos(e1) - tau2, -0.7), 0.7)  # the wheels of (100), saturated
        wo = min(max(-0.4 - tau1, -3.0), 3.0)
        t1, t2 = -0.4 - wo, 0.25 * math.cos(e1) - wv
        expect = (-wo * d1 + t1, (1 + d1) * wo * e3 - wv * d2 + t2, -(1 + d1) * wo * e2 + 0.25 * math.sin(e1))
        got = _compiled_rhs(tracking_error_rhs, errors, 0.0, (e1, e2, e3), (tau1, tau2), (d1, d2))
        assert got == pytest.approx(expect, abs=1e-14)
        rates = error_rates((e1, e2, e3), (wv, wo), (d1, d2), v_d=0.25, omega_d=-0.4)
        assert tuple(rates) == pytest.approx(got, abs=1e-14)


def test_the_error_kernel_inverts_pose_of_errors():
    rng = np.random.default_rng(8)
    e = np.column_stack([rng.uniform(-3.1, 3.1, 100), rng.uniform(-2, 2, (100, 2))])
    for ref in rng.uniform(-3, 3, (5, 3)):
        poses = pose_of_errors(e, ref)
        back = np.array([pose_errors(*p, *ref) for p in poses])  # compiled, one pose at a time
        np.testing.assert_allclose(back, e, rtol=0, atol=1e-12)
        np.testing.assert_allclose(tracking_errors(poses, ref), back, rtol=0, atol=1e-15)
    assert pose_errors(0.0, 0.0, 0.0, 1.0, 0.0, 3 * math.pi / 2) == pytest.approx((-math.pi / 2, 1.0, 0.0))


@pytest.mark.parametrize("ref", REFS, ids=lambda r: f"{r.name}-{r.omega0}")
def test_the_compiled_reference_model_is_the_python_one(ref):
    t = np.linspace(0.0, 2 * ref.period, 97)
    fast = np.array([reference_model(ref.kernel, tk) for tk in t])
    slow = np.array([ref(float(tk)) for tk in t])
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-15)
    s = ref.sample(t)
    arrays = np.column_stack([s[k] for k in ("x", "y", "v", "omega")])
    np.testing.assert_allclose(fast[:, [0, 1, 3, 4]], arrays, rtol=0, atol=1e-15)


def test_kinematics_match_96_and_saturate():
    plant = Unicycle()
    rng = np.random.default_rng(0)
    for _ in range(20):
        x, y, th, v, om, d1, d2 = rng.uniform(-2, 2, 7)
        dx = plant(0.0, (x, y, th), (v, om), (d1, d2))
        expect = ((1 + d2) * v * math.cos(th), (1 + d2) * v * math.sin(th), (1 + d1) * om)
        assert dx == pytest.approx(expect, abs=1e-14)
    limited = Unicycle(u_max=(0.7, 3.0))
    assert limited(0.0, (0, 0, 0), (5.0, -9.0), (0.0, 0.0)) == pytest.approx((0.7, 0.0, -3.0))


@pytest.mark.parametrize("ref", REFS, ids=lambda r: f"{r.name}-{r.omega0}")
def test_reference_model_98_reproduces_the_curve_from_atan2_heading(ref):
    t_end = ref.period
    x0, y0, th0, _, _ = ref(0.0)

    def rhs(t, z):
        _, _, _, v, om = ref(t)
        return [v * math.cos(z[2]), v * math.sin(z[2]), om]

    sol = solve_ivp(rhs, (0, t_end), [x0, y0, th0], rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(0, t_end, 200)
    pose = ref.pose(t)
    z = sol.sol(t).T
    assert np.max(np.abs(z[:, :2] - pose[:, :2])) < 1e-6
    assert np.max(np.abs(wrap_angle(z[:, 2] - pose[:, 2]))) < 1e-6
    # the printed θ_d(0) = 0 does not reproduce the curve when the curve does not start along +x
    wrong = solve_ivp(rhs, (0, t_end), [x0, y0, 0.0], rtol=1e-10, atol=1e-12, dense_output=True)
    assert np.max(np.abs(wrong.sol(t)[:2].T - pose[:, :2])) > 0.1


def test_thesis_initial_headings():
    assert Lemniscate()(0.0)[2] == pytest.approx(math.pi / 2)
    assert Sine()(0.0)[2] == pytest.approx(math.atan2(0.3, 0.15))


def test_reference_float_and_array_paths_agree_and_bounds():
    ref = Lemniscate()
    t = np.linspace(0, 60, 31)
    s = ref.sample(t)
    for k, tk in enumerate(t):
        x, y, th, v, om = ref(float(tk))
        assert (x, y, v, om) == pytest.approx((s["x"][k], s["y"][k], s["v"][k], s["omega"][k]), abs=1e-12)
        assert abs(wrap_angle(th - s["theta"][k])) < 1e-12
    b = ref.bounds()
    assert 0 < b["v_min"] < b["v_max"] <= 0.15 * math.sqrt(5) + 1e-9
    assert b["x"] == pytest.approx((-1, 1), abs=1e-6) and b["y"] == pytest.approx((-1, 1), abs=1e-6)
    assert Sine().bounds(t_final=20)["x"] == pytest.approx((0.0, 3.0))


def test_errors_97_are_the_rotated_position_error():
    rng = np.random.default_rng(1)
    pose = rng.uniform(-2, 2, (50, 3))
    ref = rng.uniform(-2, 2, (50, 3))
    e = tracking_errors(pose, ref)
    rot = np.array([[np.cos(pose[:, 2]), np.sin(pose[:, 2])], [-np.sin(pose[:, 2]), np.cos(pose[:, 2])]])
    world = ref[:, :2] - pose[:, :2]
    assert np.allclose(e[:, 1:], np.einsum("ijk,kj->ki", rot, world))
    assert np.allclose(np.linalg.norm(e[:, 1:], axis=1), np.linalg.norm(world, axis=1))
    assert np.all(np.abs(e[:, 0]) <= math.pi)
    assert np.allclose(np.sin(e[:, 0]), np.sin(ref[:, 2] - pose[:, 2]))


class _Tracking:
    """A smooth input u = (v_d + 0.1 sin t, ω_d + 0.2 cos 2t) along a reference (not a tracking law)."""

    def __init__(self, ref):
        self.ref = ref

    def reset(self):
        pass

    def __call__(self, t, x):
        _, _, _, v, om = self.ref(t)
        return (v + 0.1 * math.sin(t), om + 0.2 * math.cos(2 * t))


@pytest.mark.parametrize("ref", REFS[:2], ids=lambda r: r.name)
def test_error_dynamics_99_agree_with_finite_differences(ref):
    ctrl = _Tracking(ref)
    slip = Sinusoid([0.01, 0.02], [1.0, 1.0], bias=[0.01, 0.01], phase=[math.pi / 2, 0.0])
    dt = 1e-3
    traj = simulate(Unicycle(), ctrl, (0.3, -0.2, 0.4), t_final=8.0, dt=dt, disturbance=slip, method="rk4")
    t = traj.t
    e = tracking_errors(traj.x, ref.pose(t))
    e[:, 0] = np.unwrap(e[:, 0])
    fd = np.diff(e, axis=0) / dt  # u is held on [t_k, t_k+1): compare with the mean of the two end rates
    s = ref.sample(t)
    u = (traj.u[:-1, 0], traj.u[:-1, 1])
    rates = [
        error_rates(e[k], u, (traj.w[k, 0], traj.w[k, 1]), v_d=s["v"][k], omega_d=s["omega"][k])
        for k in (slice(None, -1), slice(1, None))
    ]
    rate = 0.5 * (rates[0] + rates[1])
    assert np.max(np.abs(fd - rate)[:-1]) < 1e-6  # the last w row repeats the one before
    assert np.max(np.abs(rate)) > 0.05  # the check is not vacuous


def test_lpv_form_101_equals_99():
    rng = np.random.default_rng(2)
    for _ in range(30):
        e = rng.uniform(-3, 3, 3)
        v, om, d1, d2, v_d, om_d = rng.uniform(-1, 1, 6)
        tau = np.array(virtual_inputs(e[0], (v, om), v_d=v_d, omega_d=om_d))
        lpv = error_matrix(e[0], om, d1, v_d=v_d) @ e + B @ (tau + slip_matrix((v, om)) @ [d1, d2])
        assert lpv == pytest.approx(error_rates(e, (v, om), (d1, d2), v_d=v_d, omega_d=om_d), abs=1e-12)
        back = inputs_from_virtual(e[0], tuple(tau), v_d=v_d, omega_d=om_d)
        assert back == pytest.approx((v, om), abs=1e-12)


def test_helpers():
    assert sinc(0.0) == 1.0 and sinc(math.pi) == pytest.approx(0.0, abs=1e-15)
    assert np.allclose(sinc(np.array([0.0, 1.0])), [1.0, math.sin(1.0)])
    assert wrap_angle(math.pi) == pytest.approx(math.pi) and wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert np.allclose(wrap_angle(np.array([7.0, -7.0])), [7 - 2 * math.pi, -7 + 2 * math.pi])


def test_bad_input():
    with pytest.raises(InvalidInput, match="u_max"):
        Unicycle(u_max=(0.0, 3.0))
    with pytest.raises(InvalidInput, match="u_max"):
        TrackingErrorPlant(0.2, 0.1, u_max=None)
    with pytest.raises(InvalidInput, match="omega0"):
        Lemniscate(omega0=-0.1)
    with pytest.raises(InvalidInput, match="points"):
        Sine().bounds(points=10**9)
    assert Linear  # the engine protocol accepts this plant (used above)
