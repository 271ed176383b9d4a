"""The descriptor-method LMIs (ccbook.methods.sampled.krasovskii): a known benchmark, the search, and Lemmas
8–9."""

import cvxpy as cp
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi.program import Lmi, LmiProgram
from ccbook.methods.sampled.krasovskii import largest_feasible, lemma8_lmis, margin_test
from ccbook.methods.sampled.period import Lemma8Check, Lemma9Design
from ccbook.methods.sampled.zoh import sampled_check, spectral_radii
from ccbook.sim.plants import EtExamplePlant, et_example_lpv

# Fridman's benchmark: ẋ = Ax + BKx(t_k) is stable under periodic sampling up to h ≈ 1.72 only.
A_B = np.array([[0.0, 1.0], [0.0, -0.1]])
B_B = np.array([[0.0], [0.1]])
K_B = np.array([[-3.75, -11.5]])


def _analysis(h):
    """The time-varying-delay LMI of the module notes with P free (κ = 0, no disturbance)."""
    n = 2
    var = {
        "R": cp.Variable((n, n), symmetric=True),
        "P2": cp.Variable((n, n)),
        "P3": cp.Variable((n, n)),
        "S1": cp.Variable((n, n), symmetric=True),
        "R1": cp.Variable((n, n), symmetric=True),
        "S12": cp.Variable((n, n)),
    }
    par = {
        "A0": cp.Parameter((n, n)),
        "kR": cp.Parameter((n, n), symmetric=True),
        "BK": cp.Parameter((n, n)),
        "E": cp.Parameter(pos=True),
        "h2": cp.Parameter(pos=True),
        "gamma": cp.Parameter(pos=True),
    }
    lmis = lemma8_lmis(B_B, np.zeros((n, 1)), 1, form="valid") + [
        Lmi("R ≻ 0", lambda v: v["R"], positive=True)
    ]
    program = LmiProgram("benchmark", var, par, lmis=lmis, maximize_margin=True)
    values = {"A0": A_B, "kR": np.zeros((n, n)), "BK": B_B @ K_B, "E": 1.0, "h2": h * h, "gamma": 1.0}
    return margin_test(program, values)


def test_benchmark_certified_period_is_below_the_true_limit():
    radii = spectral_radii([A_B], B_B, K_B, periods=np.linspace(0.01, 2.0, 400))[0]
    true_limit = np.linspace(0.01, 2.0, 400)[np.argmax(radii >= 1.0)]
    assert 1.70 < true_limit < 1.75
    h_cert, _, tests = largest_feasible(_analysis, 0.1, 2.0, tol=0.01, split="midpoint")
    assert 0.8 < h_cert < true_limit
    assert _analysis(true_limit)[1] is None
    assert tests >= 5


def test_search_returns_a_tested_point_and_both_splits_agree():
    seen = []

    def test(h):
        seen.append(h)
        t = 0.3 - h
        return t, (h if t > 0 else None)

    for split in ("margin", "midpoint"):
        seen.clear()
        h, found, tests = largest_feasible(test, 0.1, 1.0, tol=1e-3, split=split)
        assert h in seen and found == h and 0.3 - 1e-3 <= h < 0.3 and tests == len(seen)
    with pytest.raises(InfeasibleDesign, match="h_min"):
        largest_feasible(test, 0.5, 1.0, tol=1e-3)
    with pytest.raises(InvalidInput, match="split"):
        largest_feasible(test, 0.1, 1.0, tol=1e-3, split="golden")


@pytest.fixture(scope="module")
def example():
    from ccbook.cases import get_case

    case = get_case("et-example")
    return case, case.parse({}), case.chain(case.parse({}))


@pytest.fixture(scope="module")
def lemma9():
    return Lemma9Design(EtExamplePlant.B, EtExamplePlant.D, 4)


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
    designer = Lemma9Design(EtExamplePlant.B, EtExamplePlant.D, 4)
    design = designer.solve(
        verts, X2, 0.05, h_max=0.5, kappa2=kappa2, gamma3=gamma3, epsilon=epsilon, w_max=w_max, u_max=2.0
    )
    h_bar = design.scalars["h_bar"]
    assert design.certified and h_bar >= 0.05
    assert sampled_check(verts, EtExamplePlant.B, design.matrices["K2"], h_bar=h_bar)["passed"]


def test_printed_79_certifies_a_period_the_check_rejects(example):
    """(79) as printed with A_ψ = A0 (the shift the printed K points to) accepts K2 = 0 at any h̄."""
    _, _, chain = example
    designer = Lemma9Design(EtExamplePlant.B, EtExamplePlant.D, 1, form="thesis")
    X2 = chain["lemma7"].matrices["X2"]
    design = designer.solve(
        [EtExamplePlant.A0], X2, 0.05, h_max=2.0, kappa2=1.0, gamma3=3.0, epsilon=0.5, w_max=0.3, u_max=2.0
    )
    assert design.scalars["h_bar"] == pytest.approx(2.0)
    full = et_example_lpv((2.0, 1.0)).vertex_systems()
    assert not sampled_check(full, EtExamplePlant.B, design.matrices["K2"], h_bar=design.scalars["h_bar"])[
        "passed"
    ]


def test_lemma8_fails_at_the_thesis_h_min_and_holds_at_the_default(example):
    _, params, chain = example
    l7 = chain["lemma7"]
    verts = chain["model"].vertex_systems()
    check = Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 4)
    held = check.solve(
        verts, l7.matrices["K"], l7.matrices["R"], h_min=0.05, kappa1=0.2, gamma2=3.0, w_max=0.3
    )
    assert held.certified and held.checks["(77)"].value <= 1 and held.scalars["t"] > 0
    failed = check.solve(
        verts, l7.matrices["K"], l7.matrices["R"], h_min=0.1, kappa1=0.2, gamma2=3.0, w_max=0.3
    )
    assert not failed.certified and failed.failures() == ["(72)"] and failed.scalars["t"] < 0


def test_bad_input():
    designer = Lemma9Design(EtExamplePlant.B, EtExamplePlant.D, 4)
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
    with pytest.raises(InvalidInput, match="form"):
        Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 4, form="other")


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


def test_the_lemma_8_and_9_programs_carry_their_solver_options():
    from ccbook.methods.sampled.krasovskii import OPTIONS

    B, D = EtExamplePlant.B, EtExamplePlant.D
    for program in (Lemma8Check(B, D, 1).program, Lemma9Design(B, D, 1).program):
        assert program.options == {"CLARABEL": dict(OPTIONS["CLARABEL"])}
