"""The trigger rule (73), the switched sampler (68), the threshold set, and the exact discretisation."""

import numpy as np
import pytest

from ccbook.core.sets import Ellipsoid
from ccbook.errors import InvalidInput
from ccbook.loops import compiled_path
from ccbook.loops import simulate as loop_simulate
from ccbook.methods.sampled._trigger import (
    Rule73,
    SwitchedSampler,
    erosion_boundary,
    excursion_radius,
    rule73_fires,
    thesis_epsilon,
    threshold_level,
)
from ccbook.methods.sampled._zoh import c2d_check, sampled_check, spectral_radii, transition
from ccbook.sim._controllers import EventTriggered, Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._disturbances import Constant, RandomPiecewise, Sinusoid
from ccbook.sim._engine import simulate
from ccbook.sim.plants import EtExamplePlant, LinearPlant, et_example_lpv

B, D, A0 = EtExamplePlant.B, EtExamplePlant.D, EtExamplePlant.A0
R = np.array([[0.68, 0.49], [0.49, 2.72]])
K = np.array([[-1.04, -4.45]])
K2 = np.array([[-1.36, -3.17]])


def test_rule73_is_the_printed_comparison(rng):
    rule = Rule73(R, B, K, u_max=2.0, rho=0.7)
    for _ in range(200):
        x = rng.uniform([-1.0, -0.4], [1.0, 0.4])
        if x @ R @ x >= 1:
            continue
        held = (float(rng.uniform(-3, 3)),)
        se = 1.0 / (1.0 - x @ R @ x)
        w_held = se * x @ R @ B @ np.clip(held, -2, 2)
        w_now = se * x @ R @ B @ np.clip(K @ x, -2, 2)
        assert rule.w(tuple(x), held) == pytest.approx(w_held, rel=1e-12, abs=1e-12)
        assert rule(0.0, tuple(x), held) == bool(w_held > 0.7 * w_now)
    with pytest.raises(InvalidInput, match="rho"):
        Rule73(R, B, K, u_max=2.0, rho=0.0)


def test_rule73_decides_at_hand_made_states():
    """R = I, B = e2, K = (−1, −4), u_max = 2 at x = (0, 0.5): S_e = 1/0.75, xᵀRB = 0.5, σ(Kx) = −2.

    W(u) = 0.5 σ(u)/0.75, so W(σ(Kx)) = −4/3: a held +1 (W = 2/3) fires, a held −2 (W = −4/3) does not;
    with ρ = 0.5 the threshold is −2/3: a held −0.5 (W = −1/3) fires, a held −1.5 (W = −1) does not.
    """
    x = np.array([0.0, 0.5])
    rule = Rule73(np.eye(2), B, [[-1.0, -4.0]], u_max=2.0, rho=1.0)
    half = Rule73(np.eye(2), B, [[-1.0, -4.0]], u_max=2.0, rho=0.5)
    assert rule.w(x, (1.0,)) == pytest.approx(2 / 3) and rule.w(x, (-9.0,)) == pytest.approx(-4 / 3)
    cases = [(rule, 1.0, True), (rule, -2.0, False), (half, -0.5, True), (half, -1.5, False)]
    for trig, held, fires in cases:
        assert trig(0.0, tuple(x), (held,)) is fires
        assert bool(rule73_fires(trig.kernel, 0.0, x, np.array([held]))) is fires  # compiled


@pytest.mark.parametrize("sim", [simulate, loop_simulate], ids=["plain-python", "compiled"])
@pytest.mark.parametrize("h_min", [0.05, 0.1])
def test_event_and_switched_laws_never_update_faster_than_h_min(h_min, sim):
    rule = Rule73(R, B, K, u_max=2.0, rho=1.0)
    laws = [
        EventTriggered(SaturatedLinear(K, 2.0), rule, h_min),
        SwitchedSampler(K, 2.0, rule, K2=K2, P=1.5 * R, h_min=h_min, h_bar=0.16),
    ]
    for law in laws:
        assert compiled_path(EtExamplePlant(), law)
        run = sim(
            EtExamplePlant(), law, (-1.2, 0.45), t_final=6.0, dt=1e-3, disturbance=Sinusoid(0.15, 3.0, 0.15)
        )
        gaps = np.diff(run.updates)
        assert gaps.min() >= h_min - 1e-9 and run.updates[0] == 0.0
        assert 5 < run.updates.size < 6.0 / h_min


def test_switched_sampler_is_periodic_inside_and_sends_at_a_mode_change():
    law = SwitchedSampler(
        K, 2.0, Rule73(R, B, K, u_max=2.0, rho=1.0), K2=K2, P=1.5 * R, h_min=0.05, h_bar=0.16
    )
    run = simulate(
        EtExamplePlant(), law, (-1.2, 0.45), t_final=6.0, dt=1e-3, disturbance=Sinusoid(0.15, 3.0, 0.15)
    )
    mode = run.signals["mode"]
    inside = run.t[:-1][mode[:-1] > 0.5]
    sent_inside = np.intersect1d(np.round(run.updates, 9), np.round(inside, 9))
    assert sent_inside.size > 10
    assert np.allclose(np.diff(sent_inside)[np.diff(sent_inside) < 0.2], 0.16, atol=1.5e-3)
    with pytest.raises(InvalidInput, match="h_bar"):
        SwitchedSampler(K, 2.0, Rule73(R, B, K, u_max=2.0, rho=1.0), K2=K2, P=R, h_min=0.2, h_bar=0.1)


def test_a_trigger_of_ones_own_runs_in_plain_python_with_the_same_decisions():
    """A lambda around Rule73 (or any callable) makes the law plain Python: same updates, same run."""
    rule = Rule73(R, B, K, u_max=2.0, rho=1.0)

    def mine(t, x, held):
        return rule(t, x, held)

    pairs = [
        (
            EventTriggered(SaturatedLinear(K, 2.0), rule, 0.05),
            EventTriggered(SaturatedLinear(K, 2.0), mine, 0.05),
        ),
        (
            SwitchedSampler(K, 2.0, rule, K2=K2, P=1.5 * R, h_min=0.05, h_bar=0.16),
            SwitchedSampler(K, 2.0, mine, K2=K2, P=1.5 * R, h_min=0.05, h_bar=0.16),
        ),
    ]
    w = Sinusoid(0.15, 3.0, 0.15)
    for kernel_law, own in pairs:
        assert kernel_law.compiled and not own.compiled and not compiled_path(EtExamplePlant(), own)
        fast = loop_simulate(EtExamplePlant(), kernel_law, (-1.2, 0.45), t_final=3.0, disturbance=w)
        slow = loop_simulate(EtExamplePlant(), own, (-1.2, 0.45), t_final=3.0, disturbance=w)
        np.testing.assert_array_equal(fast.updates, slow.updates)
        np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=1e-12)


def test_the_sampled_kernels_take_any_state_and_input_size():
    """n = 3, p = 2 (as chapter 8's error state): event, switched and every-h_min laws, both paths."""
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -1.0]])
    Bm = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    Km = np.array([[-1.0, -2.0, 0.0], [0.0, -1.0, -2.0]])
    Rm, lim = np.diag([0.3, 0.4, 0.5]), (0.8, 0.5)
    rule = Rule73(Rm, Bm, Km, u_max=lim, rho=1.0)
    laws = {
        "event": EventTriggered(SaturatedLinear(Km, lim), rule, 0.05),
        "switched": SwitchedSampler(Km, lim, rule, K2=0.5 * Km, P=4.0 * Rm, h_min=0.05, h_bar=0.2),
        "every-h_min": SampleAndHold(SaturatedLinear(Km, lim), 0.05),
        "periodic": SampleAndHold(Linear(0.5 * Km), 0.2),
    }
    plant = LinearPlant(A, Bm, np.ones((3, 1)))
    w = Constant([0.05])
    assert all(compiled_path(plant, law, w) for law in laws.values())
    for name, law in laws.items():
        fast = loop_simulate(plant, law, (0.5, -0.4, 0.3), t_final=4.0, disturbance=w)
        slow = simulate(plant, law, (0.5, -0.4, 0.3), t_final=4.0, disturbance=w)
        np.testing.assert_array_equal(fast.updates, slow.updates, err_msg=name)
        np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=1e-12, err_msg=name)
        assert np.diff(fast.updates).min() >= 0.05 - 1e-9 and fast.u.shape == (4001, 2)
        assert np.all(np.abs(fast.u) <= np.array(lim) + 1e-12) or name == "periodic"
        changed = np.flatnonzero(np.any(np.diff(fast.u[:-1], axis=0) != 0, axis=1)) + 1
        assert set(changed) <= set(np.rint(fast.updates / 1e-3).astype(int)), name  # held in between
        assert np.linalg.norm(fast.x[-1]) < 0.5 * np.linalg.norm(fast.x[0]), name


def test_excursion_radius_bounds_every_hold(rng):
    """From ℰ(R), any held u in U and any |w| ≤ w_max: ‖x(t) − x(t_k)‖ ≤ ε over h_min."""
    box = (1.3, 0.65)
    verts = et_example_lpv(box).vertex_systems()
    X1 = np.linalg.inv(R)
    eps = excursion_radius(verts, X1, B, D=D, u_max=2.0, w_max=0.3, h_min=0.1)
    starts = Ellipsoid(R).sample_boundary(rng, 40) * rng.uniform(0.5, 1.0, (40, 1))
    for x0 in starts:
        u = (float(rng.choice([-2.0, 2.0])),)
        w = RandomPiecewise(0.3, 0.01, rng, t_final=0.1)
        run = simulate(EtExamplePlant(), _Hold(u), x0, t_final=0.1, dt=1e-4, disturbance=w)
        assert np.linalg.norm(run.x - x0, axis=1).max() <= eps


class _Hold:
    def __init__(self, u):
        self.u = u

    def reset(self):
        pass

    def __call__(self, t, x):
        return self.u


def test_erosion_boundary_lies_at_distance_radius_from_the_edge():
    pts = erosion_boundary(R, 0.2)
    assert len(pts) > 100
    levels = [threshold_level(R, 0.2, p) for p in pts[::10]]
    np.testing.assert_allclose(levels, 1.0, atol=1e-6)
    assert threshold_level(R, 0.2, np.zeros(2)) < 1.0
    assert len(erosion_boundary(R, 2.0)) == 0


def test_printed_epsilon_does_not_follow_from_74():
    printed_R = np.array([[0.2502, 0.0152], [0.0152, 1.2304]])
    printed_K = np.array([[-0.1394, -1.2693]])
    eps = thesis_epsilon(A0, 2.0, printed_K, R=printed_R, D=D, w_max=0.4, h_min=0.1)["epsilon"]
    assert eps == pytest.approx(1.274, abs=2e-3)
    assert abs(eps - 0.0592) > 1.0


def test_exact_discretisation_matches_python_control(rng):
    for _ in range(5):
        A = rng.normal(size=(3, 3))
        Bm = rng.normal(size=(3, 2))
        Km = rng.normal(size=(2, 3))
        h = float(rng.uniform(0.01, 0.5))
        assert c2d_check(A, Bm, Km, h=h) < 1e-10
        radii = spectral_radii([A], Bm, Km, periods=[h])
        assert radii[0, 0] == pytest.approx(max(abs(np.linalg.eigvals(transition(A, Bm, Km, h=h)))))


def test_sampled_check_flags_an_unstable_vertex():
    A_B = np.array([[0.0, 1.0], [0.0, -0.1]])
    B_B = np.array([[0.0], [0.1]])
    K_B = np.array([[-3.75, -11.5]])
    assert sampled_check([A_B], B_B, K_B, h_bar=1.6)["passed"]
    bad = sampled_check([A_B], B_B, K_B, h_bar=1.8)
    assert not bad["passed"] and bad["worst"] > 1 and bad["h"] > 1.7
    with pytest.raises(InvalidInput, match="vertex_systems"):
        spectral_radii(np.eye(2), B_B, K_B, periods=[0.1])


def test_rule73_on_the_boundary_of_the_safe_set_does_not_divide_by_zero():
    R1 = np.eye(2)
    rule = Rule73(R1, B, K, u_max=2.0, rho=1.0)
    x = (0.6, 0.8)  # xᵀRx = 1 exactly; σ(Kx) = −2 pushes inwards, a held +1 outwards
    assert np.isfinite(rule.w(x, (1.0,))) and rule.w(x, (1.0,)) > 0 > rule.w(x, (-2.0,))
    assert rule(0.0, x, (1.0,)) is True and rule(0.0, x, (-2.0,)) is False
