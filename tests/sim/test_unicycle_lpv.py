"""The shared LPV description (104) of the unicycle's error dynamics: chapters 7 and 8 agree."""

import math

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.methods.ism._lemma11 import umr_lpv
from ccbook.methods.sampled._tracking import tracking_model
from ccbook.sim._unicycle import Lemniscate, error_matrix, sinc
from ccbook.sim._unicycle_lpv import E1, E2, rho_ranges, vertex_model

LEM = Lemniscate(0.15).bounds()
V = (LEM["v_min"], LEM["v_max"])


@pytest.mark.parametrize("e1_bar", [1.0, math.pi / 2, 2.5])
def test_chapters_7_and_8_have_the_same_vertex_systems_and_weights(e1_bar):
    ch7 = umr_lpv(V, 3.0, 0.03, e1_bar=e1_bar)
    ch8 = tracking_model(V, e1_bar, 3.0, v_max=0.7, d_max=0.03)
    assert np.allclose(ch7.vertex_systems(), ch8.vertex_systems(), rtol=0, atol=1e-15)
    rho = np.random.default_rng(1).uniform([0.0, -3.1], [0.45, 3.1], (20, 2))
    assert np.allclose(ch7.weights(rho), ch8.weights(rho), rtol=0, atol=1e-12)
    # the split differs: A0 at the middle (chapter 7) or the lower end (chapter 8) of the ρ11 range
    lo, hi = ch8.rho11
    assert ch7.A0[2, 0] == pytest.approx(0.5 * (lo + hi)) and ch8.A0[2, 0] == pytest.approx(lo)
    assert lo == pytest.approx(V[0] * math.sin(e1_bar) / e1_bar)
    assert ch8.rho12 == pytest.approx((-3.09, 3.09))


def test_the_vertex_model_reproduces_a_of_101_for_either_split():
    rho11, rho12 = rho_ranges(V, 3.0, 0.5, e1_bar=1.2)
    rng = np.random.default_rng(4)
    for a0 in ("middle", "lower"):
        model = vertex_model(rho11, rho12, a0=a0)
        for _ in range(20):
            e1, om, d1 = rng.uniform(-1.2, 1.2), rng.uniform(-3, 3), rng.uniform(-0.9, 0.5)
            v_d = rng.uniform(*V)
            rho = np.array([v_d * sinc(e1), (1 + d1) * om])
            assert model.matrix(rho) == pytest.approx(error_matrix(e1, om, d1, v_d=v_d), abs=1e-12)
    corners = vertex_model(rho11, rho12).vertex_systems()
    expected = [a * E1 + b * E2 for a in rho11 for b in rho12]
    assert np.allclose(corners, expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"v_range": (0.0, 0.3)}, "v_range"),
        ({"d_max": 1.0}, "d_max"),
        ({"d_max": -0.1}, "d_max"),
        ({"e1_bar": math.pi}, "e1_bar"),
        ({"omega_max": 0.0}, "omega_max"),
    ],
)
def test_bad_bounds_are_named(kwargs, name):
    args = {"v_range": V, "omega_max": 3.0, "d_max": 0.5} | kwargs
    with pytest.raises(InvalidInput, match=name):
        rho_ranges(**args)


def test_bad_split_is_named():
    with pytest.raises(InvalidInput, match="a0"):
        vertex_model((0.1, 0.3), (-1.0, 1.0), a0="upper")
