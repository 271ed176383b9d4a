"""The interval predictors (31) and (35): polytopic description, discretisation, the bound φ̄, inclusion."""

import numpy as np
import pytest
from control import c2d, ss
from scipy.integrate import solve_ivp

from ccbook.core._lpv import polytopic_model
from ccbook.errors import InvalidInput
from ccbook.methods.interval._predictor import IntervalPredictor
from ccbook.sim.plants import IpExamplePlant

PRINTED_AJ = [
    np.array(m, float)
    for m in (
        [[0, 0.07], [0.14, 0]],
        [[0, 0.07], [-0.14, 0]],
        [[0, -0.07], [0.14, 0]],
        [[0, -0.07], [-0.14, 0]],
    )
]


def predictor(c21=0.02, w=(-0.15, 0.25)):
    plant = IpExamplePlant(0.01, c21)
    model = polytopic_model(plant.A0, plant.scheduling([7.0, 7.0]))
    return (
        IntervalPredictor(plant.A0, model.vertices, plant.B, D=plant.D, w_lo=[w[0]], w_hi=[w[1]]),
        model,
        plant,
    )


def test_printed_vertices_need_c21_002_and_the_model_reading_gives_14():
    _, model, plant = predictor(0.02)
    assert all(any(np.allclose(P, V) for V in model.vertices) for P in PRINTED_AJ)
    _, model2, _ = predictor(0.2)
    assert np.allclose(sorted(abs(model2.vertices[:, 1, 0])), 1.4) and np.allclose(
        abs(model2.vertices[:, 0, 1]), 0.07
    )


def test_polytopic_description_reproduces_the_field_with_convex_weights(rng):
    _, model, plant = predictor(0.02)
    x = rng.uniform(-7, 7, size=(3000, 2))
    w = model.weights(x)
    assert np.all(w >= 0) and np.allclose(w.sum(axis=1), 1)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", model.matrix(x), x), plant.field(x), atol=1e-12)


def test_width_dynamics_bounded_only_for_the_printed_vertices():
    assert predictor(0.02)[0].width_abscissa() < -0.15
    assert predictor(0.2)[0].width_abscissa() > 1.6  # A0 + |ΔA| unstable: no input can bound the width


def test_exact_discretisation_matches_python_control_zoh():
    ip = predictor()[0]
    for h in (0.1, 0.5):
        s = ip.sample(h, 3.5)
        d = c2d(ss(ip.calA0, np.hstack([ip.calB, np.eye(4)]), np.eye(4), 0), h, "zoh")
        np.testing.assert_allclose(s.Abar, d.A, atol=1e-12)
        np.testing.assert_allclose(s.Bbar, d.B[:, :1], atol=1e-12)
        np.testing.assert_allclose(s.G, d.B[:, 1:], atol=1e-12)


@pytest.mark.parametrize("h", [0.1, 0.2, 0.5])
def test_discretisation_bound_covers_the_exact_and_the_euler_flow(h, rng):
    ip = predictor()[0]
    s = ip.sample(h, 3.5, dt=1e-3)
    for _ in range(25):
        lo = rng.uniform(-7, 6, 2)
        z = np.concatenate([lo, lo + rng.uniform(0, 2, 2)])
        u = rng.uniform(-3.5, 3.5, 1)
        frozen = s.Abar @ z + s.Bbar @ u + s.delta_k + s.G @ ip.g(z)
        exact = solve_ivp(lambda t, y, u=u: ip.velocity(y, u), (0, h), z, rtol=1e-11, atol=1e-12).y[:, -1]
        euler = z.copy()
        for _ in range(int(round(h / 1e-3))):
            euler = euler + 1e-3 * ip.velocity(euler, u)
        bound = s.Phi @ np.abs(ip.velocity(z, u))
        for flow in (exact, euler):
            assert np.all(np.abs(flow - frozen) <= bound + 1e-10)
        nxt = s.step(z, u)
        assert np.all(nxt[:2] <= np.minimum(exact, euler)[:2] + 1e-12)
        assert np.all(nxt[2:] >= np.maximum(exact, euler)[2:] - 1e-12)


def test_uniform_bound_dominates_the_local_one(rng):
    ip = predictor()[0]
    s = ip.sample(0.2, 3.5, dt=1e-3)
    top = s.uniform_bound(-7 * np.ones(4), 7 * np.ones(4))
    z = rng.uniform(-7, 7, size=(2000, 4))
    u = rng.uniform(-3.5, 3.5, size=(2000, 1))
    assert np.all(np.abs(s.phi_bar(z, u)) <= top + 1e-12)


def test_affine_piece_is_exact_on_its_region(rng):
    ip = predictor()[0]
    s = ip.sample(0.3, 3.5)
    for _ in range(50):
        z, u = rng.uniform(-5, 5, 4), rng.uniform(-3.5, 3.5, 1)
        F, H, e, C = s.affine_piece(*s.pattern(z, u))
        np.testing.assert_allclose(F @ z + H @ u + e, s.step(z, u), atol=1e-12)
        np.testing.assert_allclose(C @ z + ip.calB @ u + ip.delta, ip.velocity(z, u), atol=1e-12)


B2, D2 = [[0.0], [1.0]], [[1.0], [1.0]]


@pytest.mark.parametrize(
    "make, argument",
    [
        (
            lambda: IntervalPredictor(
                [[-1.0, -0.5], [0.0, -1.0]], np.zeros((1, 2, 2)), B2, D=D2, w_lo=[0], w_hi=[1]
            ),
            "A0",
        ),
        (lambda: predictor(w=(0.3, 0.1)), "w_lo"),
        (lambda: predictor()[0].sample(0.0, 3.5), "h"),
        (lambda: predictor()[0].sample(-0.2, 3.5), "h"),
        (lambda: predictor()[0].sample(0.2, 3.5, dt=0.003), "dt"),
        (lambda: predictor()[0].sample(0.2, -1.0), "u_max"),
        (
            lambda: IntervalPredictor(-np.eye(2), np.zeros((2, 3, 3)), B2, D=D2, w_lo=[0], w_hi=[1]),
            "vertices",
        ),
    ],
)
def test_bad_input(make, argument):
    with pytest.raises(InvalidInput) as info:
        make()
    assert info.value.argument == argument and argument in str(info.value)
