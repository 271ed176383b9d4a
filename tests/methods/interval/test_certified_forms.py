"""The reduced invariance LMI (R) of the certified chapter-4 design against the full (F); the stacked pieces.

(R) is the Schur complement of (F) in its multiplier block (module notes of
:mod:`ccbook.methods.interval._certified`): the two programs must agree on feasibility and optimum, the
point of each must satisfy the other's LMIs, and the sign of λ_min must agree at any point.
"""

from dataclasses import replace

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.interval import _certified as certified
from ccbook.methods.interval._certified import CertifiedIntervalProblem
from ccbook.methods.interval._pieces import _phi_sigma, closed_loop_pieces
from ccbook.methods.interval._predictor import sign_patterns


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def problems(case):
    """(R) and (F) on all 16 orthants (the reduction (O) to 9 is tested on its own below)."""
    box = case.polytope(case.parse({}))
    return {
        form: CertifiedIntervalProblem(2, 1, box, form=form, orthants="all") for form in ("reduced", "full")
    }


def lmi_min_eigs(builder, values):
    """λ_min of the invariance LMI ``builder`` on every orthant at the numpy point ``values``."""
    return np.array([np.linalg.eigvalsh(builder(values, i, s)).min() for i, s in enumerate(sign_patterns(4))])


def _smallest(point, orthants):
    """The smallest λ_min of (R) over ``orthants`` at the numpy point ``point``."""
    return min(np.linalg.eigvalsh(certified._invariance(point, i, s)).min() for i, s in enumerate(orthants))


def solve_or_none(problem, values):
    try:
        return problem.program.solve(values)
    except InfeasibleDesign:
        return None


# (h, λ, κ): feasible at the cap, feasible below it, a shrunk box, a large h, and one infeasible λ
SETTINGS = [(0.2, 0.98, 1.0), (0.3, 0.97, 1.0), (0.2, 0.99, 0.9), (0.5, 0.98, 1.0), (0.1, 0.97, 1.0)]


@pytest.mark.parametrize(("h", "lam", "kappa"), SETTINGS)
def test_reduced_and_full_programs_agree(case, problems, h, lam, kappa):
    sampled = case.sampled(case.parse({"h": h}))
    values = problems["full"].parameter_values(sampled, lam, np.full(4, kappa))
    full = solve_or_none(problems["full"], values)
    reduced = solve_or_none(problems["reduced"], values)
    assert (full is None) == (reduced is None)
    if (h, lam) == (0.1, 0.97):
        assert full is None  # the setting that must be infeasible in both
        return
    assert reduced.objective == pytest.approx(full.objective, rel=1e-5)
    # each point satisfies the other form's LMI: (R) ⪰ 0 ⟺ (F) ⪰ 0
    at_reduced = {**values, **reduced.values}
    at_full = {**values, **full.values}
    assert lmi_min_eigs(certified._invariance_full, at_reduced).min() >= -1e-9
    assert lmi_min_eigs(certified._invariance, at_full).min() >= -1e-9


def test_schur_complement_sign_agrees_at_random_points(case, problems, rng):
    """Around a solution, (F) and (R) are both PSD or both not, orthant by orthant; both kinds occur."""
    sampled = case.sampled(case.parse({"h": 0.2}))
    values = problems["full"].parameter_values(sampled, 0.97, np.ones(4))
    base = problems["reduced"].program.solve(values).values
    seen = set()
    for scale in np.geomspace(1e-4, 0.3, 60):
        point = dict(values)
        for name in ["x", "Y0", "Y1", "Y2"] + [f"U{i}" for i in range(16)]:
            point[name] = base[name] * (1.0 + scale * rng.normal(size=base[name].shape))
            if name[0] in "xU":
                point[name] = np.abs(point[name])
        full = lmi_min_eigs(certified._invariance_full, point)
        reduced = lmi_min_eigs(certified._invariance, point)
        clear = (np.abs(full) > 1e-9) & (np.abs(reduced) > 1e-9)
        assert np.array_equal((full >= 0)[clear], (reduced >= 0)[clear])
        seen.update(bool(v) for v in (full >= 0)[clear])
    assert seen == {True, False}


def test_reduced_and_full_designs_agree_and_both_are_certified(case):
    """The whole design (λ search, κ steps, checks) with each form, at the default setting."""
    setting = case.parse({"h": 0.3})
    sampled = case.sampled(setting)
    box = case.polytope(setting)
    designs = {
        f: CertifiedIntervalProblem(2, 1, box, form=f, orthants="all").solve(sampled)
        for f in ("reduced", "full")
    }
    reduced, full = designs["reduced"], designs["full"]
    assert reduced.certified and full.certified, (reduced.failures(), full.failures())
    assert reduced.scalars["lambda"] == full.scalars["lambda"]
    assert reduced.scalars["kappa_steps"] == full.scalars["kappa_steps"]
    x_r, x_f = np.diag(reduced.matrices["X1"]), np.diag(full.matrices["X1"])
    assert np.allclose(x_r, x_f, rtol=2e-3)
    assert len(reduced.margins) == 33 and all(m.passed for m in reduced.margins.values())


def test_unknown_form_is_refused(case):
    with pytest.raises(InvalidInput, match="form"):
        CertifiedIntervalProblem(2, 1, case.polytope(case.parse({})), form="half")
    with pytest.raises(InvalidInput, match="orthants"):
        CertifiedIntervalProblem(2, 1, case.polytope(case.parse({})), orthants="half")


def test_the_dropped_orthants_hold_no_interval(rng):
    """(O): 9 of the 16 orthants of (x̲1, x̲2, x̄1, x̄2) hold intervals; every interval lies in one of them."""
    kept = certified.interval_orthants(2)
    assert kept.shape == (9, 4) and len({tuple(s) for s in kept}) == 9
    dropped = [s for s in sign_patterns(4) if not any(np.array_equal(s, k) for k in kept)]
    assert len(dropped) == 7 and all(np.any((s[:2] == 1) & (s[2:] == 0)) for s in dropped)
    lo = rng.normal(size=(5000, 2))
    z = np.hstack([lo, lo + np.abs(rng.normal(size=(5000, 2)))])  # x̲ ≤ x̄
    signs = (z >= 0).astype(float)
    assert all(any(np.array_equal(s, k) for k in kept) for s in signs)


def test_the_program_on_interval_orthants_relaxes_the_one_on_all(case, problems):
    """The point of the 16-orthant program satisfies the 9-orthant one: its optimum is at least as large."""
    box = case.polytope(case.parse({}))
    nine = CertifiedIntervalProblem(2, 1, box)
    assert len(nine.orthants) == 9 and len(nine.lmis) == 19
    sampled = case.sampled(case.parse({"h": 0.2}))
    values = problems["reduced"].parameter_values(sampled, 0.97, np.ones(4))
    full = problems["reduced"].program.solve(values)
    mine = nine.parameter_values(sampled, 0.97, np.ones(4))
    index = [int(np.flatnonzero((sign_patterns(4) == s).all(axis=1))[0]) for s in nine.orthants]
    point = {**mine, **{k: v for k, v in full.values.items() if not k.startswith("U")}}
    point.update({f"U{i}": full.values[f"U{j}"] for i, j in enumerate(index)})
    assert _smallest(point, nine.orthants) >= -1e-9
    assert nine.program.solve(mine).objective >= full.objective * (1.0 - 1e-6)


def test_the_reduced_design_is_checked_on_all_256_pieces_and_falls_back_when_not_certified(case, monkeypatch):
    setting = case.parse({"h": 0.3})
    sampled, box = case.sampled(setting), case.polytope(setting)
    problem = CertifiedIntervalProblem(2, 1, box)
    design = problem.solve(sampled)
    assert design.certified and "256 affine pieces" in design.checks["per_piece_worst_level"].detail
    assert len(design.margins) == 19 and problem._complete is None
    record = problem._record

    def failing(*args):  # as if a piece of a dropped orthant failed its check
        made = record(*args)
        bad = replace(made.checks["per_piece_worst_level"], passed=False)
        return replace(made, checks={**made.checks, "per_piece_worst_level": bad})

    monkeypatch.setattr(problem, "_record", failing)
    fallback = problem.solve(sampled)
    assert problem._complete is not None and len(fallback.margins) == 33 and fallback.certified


@pytest.mark.parametrize("h", [0.2, 0.5])
def test_stacked_pieces_are_the_per_piece_formulas(case, h, rng):
    """closed_loop_pieces, computed as stacks, equals affine_piece and the solve for u piece by piece."""
    sampled = case.sampled(case.parse({"h": h}))
    ip = sampled.ip
    gains = {k: rng.normal(size=(1, 4)) for k in ("K0", "K1", "K2", "S1")}
    gains["S1"] *= 0.01
    pieces = closed_loop_pieces(sampled, gains)
    assert pieces.A.shape == (256, 4, 4)
    j = 0
    for s in sign_patterns(4):
        Ks = gains["K0"] + gains["K1"] * s - gains["K2"] * (1.0 - s)
        for sigma in sign_patterns(4):
            F, H, e, C = sampled.affine_piece(s.astype(bool), sigma.astype(bool))
            PhiS = _phi_sigma(sampled, sigma)
            lhs = np.eye(1) - gains["S1"] @ PhiS @ ip.calB
            K = np.linalg.solve(lhs, Ks + gains["S1"] @ PhiS @ C)
            k = np.linalg.solve(lhs, gains["S1"] @ (sampled.delta_k + PhiS @ ip.delta))
            assert np.array_equal(pieces.s[j], s) and np.array_equal(pieces.sigma[j], sigma)
            np.testing.assert_allclose(pieces.A[j], F + H @ K, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(pieces.e[j], e + H @ k, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(pieces.C[j], C + ip.calB @ K, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(pieces.c0[j], ip.delta + ip.calB @ k, rtol=1e-13, atol=1e-15)
            j += 1


@pytest.mark.parametrize(("h", "solves", "lam"), [(0.3, 2, 0.98), (0.2, 3, 0.99)])
def test_search_stops_without_a_direction_solve_when_a_start_reaches_the_cap(case, problems, h, solves, lam):
    """At h = 0.3 the start λ = 0.98 reaches the box's cap: no third solve; at h = 0.2 the walk goes on."""
    problem = problems["reduced"]
    sampled = case.sampled(case.parse({"h": h}))
    calls = []
    solve = problem.program.solve

    def counted(values, *args, **kwargs):
        calls.append(values["lam"])
        return solve(values, *args, **kwargs)

    problem.program.solve = counted
    try:
        found, solution = problem._search(sampled, np.ones(4), "CLARABEL", certified.LAMBDAS)
    finally:
        del problem.program.solve
    assert found == lam and len(calls) == solves
    assert solution.objective >= problem._cap(np.ones(4)) * (1.0 - 1e-6)
