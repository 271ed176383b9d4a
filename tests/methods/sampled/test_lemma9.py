"""Lemma 9 and Algorithm 5.2 (ccbook.methods.sampled._lemma9): certified periods pass the exact check."""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.sampled._lemma9 import Lemma9Problem
from ccbook.methods.sampled._zoh import sampled_check
from ccbook.sim.plants import EtExamplePlant, et_example_lpv


@pytest.fixture(scope="module")
def lemma9():
    return Lemma9Problem(EtExamplePlant.B, EtExamplePlant.D, 4)


@pytest.mark.parametrize(
    "kappa2, gamma3, epsilon, w_max",
    [
        (0.3, 3.0, 0.2, 0.3),
        (0.5, 3.0, 0.2, 0.3),
        (0.3, 10.0, 0.5, 0.3),
        (0.2, 2.0, 0.3, 0.25),
        (0.1, 1.0, 0.2, 0.2),
    ],
)
def test_every_certified_period_passes_the_independent_check(example, kappa2, gamma3, epsilon, w_max):
    _, _, chain = example
    X2 = chain["lemma7"].matrices["X2"]
    verts = chain["model_P"].vertex_systems()
    designer = Lemma9Problem(EtExamplePlant.B, EtExamplePlant.D, 4)
    design = designer.solve(
        verts, X2, 0.05, h_max=0.5, kappa2=kappa2, gamma3=gamma3, epsilon=epsilon, w_max=w_max, u_max=2.0
    )
    h_bar = design.scalars["h_bar"]
    assert design.certified and h_bar >= 0.05
    assert sampled_check(verts, EtExamplePlant.B, design.matrices["K2"], h_bar=h_bar)["passed"]


def test_printed_79_certifies_a_period_the_check_rejects(example):
    """(79) as printed with A_ψ = A0 (the shift the printed K points to) accepts K2 = 0 at any h̄."""
    _, _, chain = example
    designer = Lemma9Problem(EtExamplePlant.B, EtExamplePlant.D, 1, form="thesis")
    X2 = chain["lemma7"].matrices["X2"]
    design = designer.solve(
        [EtExamplePlant.A0], X2, 0.05, h_max=2.0, kappa2=1.0, gamma3=3.0, epsilon=0.5, w_max=0.3, u_max=2.0
    )
    assert design.scalars["h_bar"] == pytest.approx(2.0)
    full = et_example_lpv((2.0, 1.0)).vertex_systems()
    assert not sampled_check(full, EtExamplePlant.B, design.matrices["K2"], h_bar=design.scalars["h_bar"])[
        "passed"
    ]


def test_bad_input():
    designer = Lemma9Problem(EtExamplePlant.B, EtExamplePlant.D, 4)
    verts = et_example_lpv((1.0, 0.5)).vertex_systems()
    with pytest.raises(InvalidInput, match="h_max"):
        designer.solve(
            verts, np.eye(2), 0.1, h_max=0.05, kappa2=0.3, gamma3=3.0, epsilon=0.2, w_max=0.3, u_max=2.0
        )
    with pytest.raises(InvalidInput, match="kappa2"):
        designer.solve(
            verts, np.eye(2), 0.1, h_max=0.5, kappa2=-0.3, gamma3=3.0, epsilon=0.2, w_max=0.3, u_max=2.0
        )
    with pytest.raises(InvalidInput, match="vertices"):
        designer.solve(
            verts[:2], np.eye(2), 0.1, h_max=0.5, kappa2=0.3, gamma3=3.0, epsilon=0.2, w_max=0.3, u_max=2.0
        )


@settings(max_examples=20, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(
    kappa2=st.floats(0.05, 1.0),
    gamma3=st.floats(0.5, 20.0),
    epsilon=st.floats(0.05, 1.0),
    w_max=st.floats(0.1, 0.35),
)
def test_property_certified_periods_pass_the_check(example, lemma9, kappa2, gamma3, epsilon, w_max):
    _, _, chain = example
    verts = chain["model_P"].vertex_systems()
    designer = lemma9
    try:
        design = designer.solve(
            verts,
            chain["lemma7"].matrices["X2"],
            0.05,
            h_max=0.5,
            kappa2=kappa2,
            gamma3=gamma3,
            epsilon=epsilon,
            w_max=w_max,
            u_max=2.0,
        )
    except InfeasibleDesign:
        assume(False)
    assert sampled_check(verts, EtExamplePlant.B, design.matrices["K2"], h_bar=design.scalars["h_bar"])[
        "passed"
    ]
