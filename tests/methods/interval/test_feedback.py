"""Lemma 6: the dissipation form is a dissipation inequality, the printed form's flaws, the safe set."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.core.sets import Ellipsoid
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._program import recheck
from ccbook.methods.interval._controller import feedback_law
from ccbook.methods.interval._feedback import IntervalFeedbackProblem
from ccbook.methods.interval._safe_set import orthant_gains
from ccbook.thesis.ch4 import LEMMA6

# The printed solution of section 4.4 (h = 0.2, gamma = 1e2, alpha = 1e4), from ccbook.thesis
PRINTED = LEMMA6


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def setup(case):
    params = case.parse({"form": "dissipation"})
    return params, case.sampled(params), case.design(params)


def closed_loop_step(design, sampled, z, d):
    """(35) under (37) with an arbitrary input d in place of d_k."""
    m = design.matrices
    u = m["K0"] @ z + m["K1"] @ np.maximum(z, 0) + m["K2"] @ np.maximum(-z, 0) + m["S1"] @ d
    return sampled.Abar @ z + sampled.Bbar @ u + d + sampled.G @ sampled.ip.g(z)


def test_dissipation_design_passes_its_lmis_and_set_checks_but_is_not_certified(setup):
    _, _, design = setup
    assert all(m.passed for m in design.margins.values())
    assert design.checks["safe_set_in_constraints"].passed and design.checks["input_bound_on_safe_set"].passed
    # the a-priori budget does not cover the discretisation error at h = 0.2: reported, not hidden
    assert (
        not design.checks["discretisation_budget"].passed and design.checks["discretisation_budget"].value > 1
    )
    # judged by the exact conditions too: the interval leaves 𝒳 between samples from the edge of its ℛ
    assert design.checks["inter_sample_in_constraints"].value > 1 and not design.certified


def test_dissipation_inequality_holds_for_every_state_and_input(setup, rng):
    _, sampled, design = setup
    P, R0, a = design.matrices["P"], design.matrices["R0"], design.scalars["alpha"]
    z = rng.normal(scale=4.0, size=(4000, 4))
    d = rng.normal(scale=0.1, size=(4000, 4))
    for zi, di in zip(z, d):
        nxt = closed_loop_step(design, sampled, zi, di)
        assert nxt @ P @ nxt - (1 - a) * zi @ P @ zi - di @ R0 @ di <= 1e-9 * (1 + zi @ P @ zi)


def test_safe_set_is_invariant_and_safe_by_simulation_from_its_boundary(case, setup, rng):
    params, sampled, design = setup
    R = Ellipsoid(design.matrices["R"])
    box = case.polytope(params)
    starts = R.sample_boundary(rng, 60)
    starts = starts[starts[:, :2].sum(axis=1) <= starts[:, 2:].sum(axis=1)]  # keep genuine intervals
    worst = 0.0
    for z in starts:
        for _ in range(60):
            u = feedback_law(design, sampled, z)
            assert np.all(np.abs(u) <= sampled.u_max)
            assert box.contains(z[:2]) and box.contains(z[2:])
            z = sampled.step(z, u)
            worst = max(worst, R.level(z))
    assert worst <= 1.0 + 1e-9


def test_resolve_for_a_new_h_uses_the_compiled_problem(case):
    params = case.parse({"form": "dissipation"})
    designer = case.problem(params, "dissipation")
    problem = designer.program.problem
    d2 = case.design(params)
    d3 = case.design(case.parse({"h": 0.3, "form": "dissipation"}))
    assert designer.program.problem is problem
    assert not np.allclose(d2.matrices["K0"], d3.matrices["K0"])


@pytest.mark.parametrize("h", [0.1, 0.2, 0.3, 0.5])
def test_tuning_finds_a_design_for_every_thesis_h(case, h):
    params = case.parse({"h": h})
    design = IntervalFeedbackProblem(2, 1, case.polytope(params)).tune(case.sampled(params))
    assert design.checks["safe_set_in_constraints"].passed and design.checks["input_bound_on_safe_set"].passed


def test_printed_alpha_is_infeasible_and_the_printed_safe_set_leaves_the_constraints(case):
    params = case.parse({"form": "thesis", "alpha": 1e4})
    with pytest.raises(InfeasibleDesign):
        case.design(params)
    thesis = case.design(case.parse({"form": "thesis", "alpha": 1e-3}))
    assert thesis.checks["(39) printed"].passed  # q̄ = α/ε as printed: trivially met
    assert not thesis.checks["safe_set_in_constraints"].passed  # ℛ = {ẑᵀX1⁻¹ẑ ≤ ε/α} is not inside 𝒳


def test_printed_38b_does_not_give_the_decrease_it_claims():
    # one diagonal entry: the printed (38b) holds, but for ẑ < 0 the Q/R terms add, not subtract
    q0, q1, q2, r1, r2, alpha, p = 1.0, -0.5, -0.5, 1.0, 1.0, 1.0, 1.0
    assert q0 + min(q1, q2) + 2 * min(r1, r2) >= alpha * p
    z = -1.0
    zp, zm = max(z, 0), max(-z, 0)
    terms = -q0 * z * z - q1 * zp * zp - q2 * zm * zm - 2 * r1 * z * zp - 2 * r2 * z * zm
    assert terms > -alpha * p * z * z
    assert q0 + q2 - 2 * r2 < alpha * p  # the corrected condition fails, as it should


def test_printed_numbers_fail_the_printed_38a_and_meet_38b_only_for_tiny_alpha(case):
    params = case.parse({"form": "thesis"})
    designer = case.problem(params, "thesis")
    sampled = case.sampled(params)
    x1 = 1.0 / np.array(PRINTED["P"])
    point = {k: np.array(PRINTED[k]) for k in ("q0", "q1", "q2", "r0", "r1", "r2")}
    point.update(x1=x1, r3=np.zeros(4))
    for i, key in enumerate(("K0", "K1", "K2", "S1")):
        point[f"Y{i}"] = (x1 * np.array(PRINTED[key])).reshape(4, 1)
    for alpha, ok in ((1e4, False), (1e-4, True)):
        values = {**designer.parameter_values(sampled, alpha, 5e3, gamma=1e2), **point}
        margins = recheck(designer.lmis, values)
        assert not margins["(38a) printed"].passed
        assert margins["(38b) printed"].passed is ok


def test_orthant_gains_reproduce_the_law():
    rng = np.random.default_rng(3)
    K0, K1, K2 = (rng.normal(size=(1, 4)) for _ in range(3))
    Ks = orthant_gains(K0, K1, K2)
    for z in rng.normal(size=(50, 4)):
        s = int("".join("1" if v >= 0 else "0" for v in z), 2)
        direct = K0 @ z + K1 @ np.maximum(z, 0) + K2 @ np.maximum(-z, 0)
        np.testing.assert_allclose(Ks[s] @ z, direct, atol=1e-12)


@pytest.mark.parametrize(
    "overrides, argument",
    [({"alpha": 1.5}, "alpha"), ({"alpha": 0.0}, "alpha"), ({"r0_bound": -1.0}, "r0_bound")],
)
def test_bad_tuning_is_refused(case, overrides, argument):
    with pytest.raises(InvalidInput) as info:
        case.design(case.parse({**overrides, "form": "dissipation"}))
    assert info.value.argument == argument
