"""The certified chapter-4 design: every hypothesis by name, the per-piece worst case recomputed
independently, the inter-sample bound against an accurate ODE solution, and falsification runs of the
sampled loop integrated by scipy between samples."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ccbook.cases import get_case
from ccbook.methods.interval._controller import IntervalPredictorController
from ccbook.methods.interval._intersample import InterSample
from ccbook.methods.interval._predictor import sign_patterns
from ccbook.methods.interval._safe_set import interval_faces

HS = [0.1, 0.2, 0.3, 0.5]
HYPOTHESES = (
    "per_piece_worst_level",
    "safe_set_in_constraints",
    "input_bound_on_safe_set",
    "inter_sample_in_constraints",
    "predictor_metzler",
    "comparison_bounds_nonnegative",
    "handover_reached",
    "mpc_phase_in_constraints",
)


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def designs(case):
    return {h: case.design(case.parse({"h": h})) for h in HS}


def independent_pieces(sampled, m):
    """(A, e) of (35)+(37) with S1 = 0 on every (orthant, velocity sign), written out from (35) itself."""
    ip = sampled.ip
    sign = np.r_[-np.ones(ip.n), np.ones(ip.n)]
    out = []
    for s in sign_patterns(2 * ip.n):
        S = np.diag(s)
        K = m["K0"] + m["K1"] @ S - m["K2"] @ (np.eye(len(s)) - S)
        g = ip.calA1 @ S - ip.calA2 @ (np.eye(len(s)) - S)  # g(z) = g z on the orthant
        for sig in sign_patterns(2 * ip.n):
            Phi_s = np.diag(sign) @ sampled.Phi @ np.diag(2 * sig - 1)  # φ̄ = Φ_s c there
            vel = ip.calA0 + g + ip.calB @ K
            A = sampled.Abar + sampled.Bbar @ K + sampled.G @ g + Phi_s @ vel
            out.append((A, sampled.delta_k + Phi_s @ ip.delta))
    return out


def trust_region_max(A, e, x):
    """max over ||y|| <= 1 of ||M y + b||^2 by the quadratic eigenvalue problem (Gander, Golub, von Matt)."""
    r = np.sqrt(x)
    M, b = A * r[None, :] / r[:, None], e / r
    Q, g = M.T @ M, M.T @ b
    m = len(b)
    comp = np.block([[np.zeros((m, m)), np.eye(m)], [-(Q @ Q - np.outer(g, g)), 2 * Q]])
    ev = np.linalg.eigvals(comp)
    nu = max(v.real for v in ev if abs(v.imag) < 1e-9 * (1 + abs(v)))
    return b @ b + nu + g @ np.linalg.solve(nu * np.eye(m) - Q, g)


@pytest.mark.parametrize("h", HS)
def test_default_design_is_certified_with_every_hypothesis_named(designs, h):
    d = designs[h]
    assert d.form == "valid" and d.feasible and d.certified, d.failures()
    assert set(HYPOTHESES) <= set(d.checks)
    for name in HYPOTHESES[:4]:
        assert d.checks[name].value <= 1.0
    assert 0.0 < d.scalars["lambda"] < 1.0 and d.scalars["handover_time"] > 0  # z0 is not in ℛ: MPC first
    assert d.to_dict()["certified"] is True


@pytest.mark.parametrize("h", HS)
def test_per_piece_worst_case_recomputed_independently(case, designs, h, rng):
    d = designs[h]
    sampled = case.sampled(case.parse({"h": h}))
    x = np.diag(d.matrices["X1"])
    worst = [trust_region_max(A, e, x) for A, e in independent_pieces(sampled, d.matrices)]
    assert len(worst) == 256 and max(worst) <= 1.0
    assert max(worst) == pytest.approx(d.checks["per_piece_worst_level"].value, abs=1e-7)
    # no sampled boundary point does worse than the closed form, and some come close
    y = rng.normal(size=(4000, 4))
    z = y / np.linalg.norm(y, axis=1)[:, None] * np.sqrt(x)
    levels = [
        (((z @ A.T + e) ** 2) / x).sum(axis=1).max() for A, e in independent_pieces(sampled, d.matrices)
    ]
    assert max(levels) <= max(worst) + 1e-12 and max(levels) > max(worst) - 0.05


def test_every_lmi_passes_its_numpy_recheck(designs):
    for d in designs.values():
        # 2 LMIs on each of the 9 orthants that hold intervals, and the box
        assert len(d.margins) == 19 and all(m.passed for m in d.margins.values())


@pytest.mark.parametrize("h", [0.2, 0.5])
def test_inter_sample_bounds_dominate_an_accurate_solution(case, designs, h, rng):
    params = case.parse({"h": h})
    sampled, d = case.sampled(params), designs[h]
    faces = interval_faces(case.polytope(params))
    bound = InterSample(sampled, faces)
    ip, m = sampled.ip, d.matrices
    for _ in range(30):
        z = rng.normal(size=4)
        z *= rng.uniform(0.5, 1.0) / np.sqrt(np.sum(z**2 / np.diag(m["X1"])))  # inside ℛ
        u = m["K0"] @ z + m["K1"] @ np.maximum(z, 0) + m["K2"] @ np.maximum(-z, 0)
        sol = solve_ivp(
            lambda t, y, u=u: ip.velocity(y, u), (0, h), z, rtol=1e-10, atol=1e-12, dense_output=True
        )
        top = (sol.sol(np.linspace(0, h, 2001)).T @ faces.T).max(axis=0)
        assert np.all(top <= bound.peak(z, u) + 1e-9)
        assert np.all(top <= d.checks["inter_sample_in_constraints"].value + 1e-9)


def plant_rhs(params):
    c12, c21 = params["c12"], params["c21"]
    return lambda t, x, u, w: [-x[0] + (1 + c12 * x[0]) * x[1] + w, (c21 * x[0] - 1) * x[1] + u + w]


def falsify_run(case, params, design, start, disturbance, samples):
    """The sampled loop with the plant integrated by solve_ivp between samples and switching times.

    ``start`` is (z0, x0), the initial interval and the plant's state in it; ``disturbance`` is
    (w_of_t, switches), the disturbance and the times at which it may jump.
    """
    (z0, x0), (w_of_t, switches) = start, disturbance
    sampled = case.sampled(params)
    law = IntervalPredictorController(sampled, z0, "feedback", design=design)
    law.reset()
    rhs, h, x = plant_rhs(params), params["h"], np.asarray(x0, float)
    worst_box, worst_level, outside = 0.0, 0.0, 0
    for k in range(samples):
        u = law(k * h, tuple(x))[0]
        z = law.log["z"][-1]
        worst_level = max(worst_level, float(z @ design.matrices["P"] @ z))
        outside += int(np.any(x < z[:2] - 1e-9) or np.any(x > z[2:] + 1e-9))
        cuts = [k * h] + [t for t in switches if k * h < t < (k + 1) * h] + [(k + 1) * h]
        for a, b in zip(cuts[:-1], cuts[1:]):
            w = w_of_t(0.5 * (a + b))
            sol = solve_ivp(rhs, (a, b), x, args=(u, w), rtol=1e-9, atol=1e-11, dense_output=True)
            path = sol.sol(np.linspace(a, b, 25)).T
            worst_box = max(worst_box, float(np.max(np.abs(path) / np.array(params["x_bar"]))))
            x = sol.y[:, -1]
    return worst_box, worst_level, outside


@pytest.mark.parametrize("h", HS)
def test_falsification_from_the_boundary_of_R_with_extreme_disturbances(case, designs, h, rng):
    params = case.parse({"h": h})
    d = designs[h]
    r = np.sqrt(np.diag(d.matrices["X1"]))
    starts = []
    while len(starts) < 3:  # points of ∂ℛ that are genuine intervals
        y = rng.normal(size=4)
        z = y / np.linalg.norm(y) * r
        if np.all(z[:2] < z[2:]):
            starts.append(z)
    lo, hi = params["w_lo"], params["w_hi"]
    for z0 in starts:
        x0 = np.where(rng.random(2) < 0.5, z0[:2], z0[2:])  # a corner of the initial interval
        switches = np.sort(rng.uniform(0, 3.0, 6))
        bang = lambda t, s=switches: hi if np.sum(s < t) % 2 else lo  # noqa: E731
        for w_of_t in (lambda t: lo, lambda t: hi, bang):
            box, level, outside = falsify_run(case, params, d, (z0, x0), (w_of_t, switches), int(3.0 / h))
            assert box <= 1.0 and level <= 1.0 + 1e-9 and outside == 0


def test_printed_and_dissipation_forms_are_not_certified(case):
    thesis = case.design(case.parse({"form": "thesis", "alpha": 1e-3}))
    dissipation = case.design(case.parse({"form": "dissipation"}))
    assert thesis.feasible and not thesis.certified
    assert not thesis.checks["safe_set_in_constraints"].passed
    assert dissipation.feasible and not dissipation.certified
    assert {"discretisation_budget", "inter_sample_in_constraints"} <= set(dissipation.failures())


def test_handover_check_fails_for_an_initial_interval_at_the_edge(case):
    # x̄1 = 6.98 rising: the interval leaves 𝒳 within the first period whatever the MPC does
    params = case.parse({"z0": (3.2, 3.2, 6.98, 6.9), "x0": (5.0, 5.0)})
    d = case.design(params)
    assert d.feasible and not d.certified and d.failures() == ["mpc_phase_in_constraints"]
    assert d.checks["mpc_phase_in_constraints"].value > 1.0
