"""Chapter 7: LPV (104), Lemma 11, unit-vector ISM, Theorem 4's hypotheses, cases umr-lemniscate, umr-sine."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ccbook import falsify, get_case
from ccbook.cases.umr import run_table
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.ism._lemma11 import SINC_MIN, Lemma11Problem, a_max, error_polytope, f_max, umr_lpv
from ccbook.methods.ism._unit_vector import UnitVectorGain
from ccbook.sim._unicycle import Lemniscate, Sine, error_matrix, sinc
from ccbook.thesis import ch7

LEM = Lemniscate(0.15).bounds()
THESIS_MEANS = {"umr-lemniscate": 0.0263, "umr-sine": 0.0245}  # Tables 2 and 3, mean e_xy [m]


@pytest.fixture(scope="module", params=["umr-lemniscate", "umr-sine"])
def certified(request):
    case = get_case(request.param)
    params = case.parse({})
    return case, params, case.design(params)


def test_lpv_104_reproduces_a_of_101_on_the_admissible_set():
    model = umr_lpv((LEM["v_min"], LEM["v_max"]), 3.0, 0.8, e1_bar=math.pi / 2)
    assert model.vertices.shape == (4, 3, 3)
    assert np.all(model.A0 - np.diag(np.diag(model.A0)) >= 0)  # Metzler
    rng = np.random.default_rng(3)
    for _ in range(50):
        e1 = rng.uniform(-math.pi / 2, math.pi / 2)
        om, d1 = rng.uniform(-3, 3), rng.uniform(-0.99, 0.8)
        v_d = rng.uniform(LEM["v_min"], LEM["v_max"])
        rho = np.array([v_d * sinc(e1), (1 + d1) * om])
        alpha = model.weights(rho)
        assert np.all(alpha >= 0) and alpha.sum() == pytest.approx(1.0)
        assert model.matrix(rho) == pytest.approx(error_matrix(e1, om, d1, v_d=v_d), abs=1e-12)
    # the turn-rate vertices are ±(1 + d_max) ω_max = ±5.4, as printed in (117)
    assert np.max(np.abs(model.vertices[:, 1, 2])) == pytest.approx(5.4)


def test_printed_a_max_and_f_max_do_not_follow():
    printed_norms = [np.linalg.norm(A, 2) for A in ch7.A_VERTICES]
    assert min(printed_norms) > 7.0  # ‖A_j‖ ≈ 7.6, so Σ α*‖A_j‖ cannot be 0.216
    model = umr_lpv((LEM["v_min"], LEM["v_max"]), 3.0, 0.8)
    assert a_max(model) == pytest.approx(5.4)  # the matched part G A_j: the e3 coupling of row 2
    assert abs(a_max(model) - ch7.BOUNDS["A2_max"]) > 5
    assert f_max(0.8, 0.7, 3.0, form="thesis") == pytest.approx(ch7.BOUNDS["F1_max"])
    assert f_max(0.8, 0.7, 3.0) > ch7.BOUNDS["F1_max"]  # ‖(ω d1, v d2)‖ exceeds d_max max(v, ω)


def test_printed_tau_max_follow_from_other_reference_speeds():
    lem, sine = Lemniscate(0.2).bounds(), Sine(0.1).bounds()
    assert lem["omega_max"] + 3.0 == pytest.approx(ch7.LEMNISCATE["tau_max"][0], abs=1e-4)
    assert lem["v_max"] + 0.7 == pytest.approx(ch7.LEMNISCATE["tau_max"][1], abs=1e-4)
    assert sine["omega_max"] + 3.0 == pytest.approx(ch7.SINE["tau_max"][0], abs=1e-4)
    assert sine["v_max"] + 0.7 == pytest.approx(ch7.SINE["tau_max"][1], abs=1e-4)


def test_vertex_form_needs_the_e1_bound():
    v = (LEM["v_min"], LEM["v_max"])
    free = umr_lpv(v, 3.0, 0.8)
    assert free.vertices[:, 2, 0].min() + free.A0[2, 0] == pytest.approx(LEM["v_max"] * SINC_MIN)
    with pytest.raises(InfeasibleDesign):
        Lemma11Problem(free, error_polytope(6.0), two_stage=False).solve([1.5263, 0.3162], 0.3)
    bounded = Lemma11Problem(
        umr_lpv(v, 3.0, 0.8, e1_bar=math.pi / 2), error_polytope(6.0, math.pi / 2), two_stage=False
    )
    design = bounded.solve([1.5263, 0.3162], 0.3)
    assert design.feasible and design.certified
    half_e2 = math.sqrt(design.matrices["X1"][1, 1])
    assert half_e2 < 0.2  # thin in e2
    e0 = np.array([math.pi / 2, -0.4, 0.0])  # the thesis's lemniscate start
    assert e0 @ design.matrices["R"] @ e0 > 1


def test_printed_form_is_judged_by_the_vertex_form():
    case = get_case("umr-lemniscate")
    design = case.design(case.parse(case.thesis_setting()))
    assert design.form == "thesis" and design.feasible
    assert not design.certified
    assert not design.checks["valid (114a) at this point"].passed
    assert not design.checks["(115)[2]"].passed and not design.checks["wheel_limits"].passed


def test_certified_design_lists_theorem4_hypotheses(certified):
    case, params, design = certified
    assert design.certified
    names = {h["name"] for h in design.hypotheses()}
    for key in ("(115)[1]", "(115)[2]", "e0_in_safe_set", "workspace", "wheel_limits", "assumption_9"):
        assert key in names
    gain = UnitVectorGain(design.scalars["kappa"], design.scalars["f_max"], design.scalars["a_max"])
    assert gain.peak(design.matrices["R"]) <= np.min(design.matrices["u_Imax"])
    tau = design.matrices["tau_max"]
    assert np.all(design.matrices["u_Imax"] + design.matrices["u0max"] <= tau + 1e-12)


@pytest.mark.parametrize("slip", ["thesis", "extreme"])
def test_tracking_and_constraints_under_the_worst_admissible_slip(certified, slip):
    case, params, design = certified
    p = case.parse(dict(params, slip=slip))
    traj, m = case.simulate(p, design=design)
    assert m["max_constraint"] <= 1.0
    assert m["max_abs_u"][0] <= p["v_max"] and m["max_abs_u"][1] <= p["omega_max"]
    e = np.column_stack([traj.signals[f"e{i}"] for i in (1, 2, 3)])
    R = design.matrices["R"]
    assert np.max(np.einsum("ij,jk,ik->i", e, R, e)) <= 1.0 + 1e-6  # never leaves ℰ(R)
    assert np.linalg.norm(e[-1]) < 2e-3
    assert np.max(np.abs(traj.w)) == pytest.approx(0.03, abs=1e-3)  # both slips reach d_max = 0.03
    assert m["rms"]["e_xy"] <= THESIS_MEANS[case.name]


def test_thesis_setting_breaks_the_workspace_and_starts_outside():
    case = get_case("umr-lemniscate")
    p = case.parse(case.thesis_setting())
    traj, m = case.simulate(p)
    assert m["max_constraint"] > 1.0  # the robot leaves |x| ≤ 1.5 on the way to the reference
    assert not m["certified"]
    table = run_table(traj)
    assert table["e_xy"][0] >= 0.4 and table["e_theta"][0] == pytest.approx(90.0)  # the printed start


def test_sine_table_max_heading_error_is_the_printed_start():
    case = get_case("umr-sine")
    traj, _ = case.simulate(case.parse(case.thesis_setting()))
    assert run_table(traj)["e_theta"][0] == pytest.approx(ch7.TABLES["sine"]["e_theta"][0], abs=0.01)


def test_budget_failure_is_explained():
    case = get_case("umr-lemniscate")
    with pytest.raises(InfeasibleDesign, match="budget"):
        case.design(case.parse({"d_max": 0.3}))


@pytest.mark.parametrize(
    "over, key",
    [
        ({"v_max": 0.0}, "v_max"),
        ({"v_max": 0.3}, "v_max"),
        ({"d_max": 1.0}, "d_max"),
        ({"x_wall": 0.9}, "x_wall"),  # the parameter set, not the internal x_bounds
        ({"omega_max": 0.5}, "omega_max"),
        ({"omega0": -0.1}, "omega0"),
    ],
)
def test_bad_input(over, key):
    with pytest.raises(InvalidInput, match=key) as info:
        get_case("umr-lemniscate").parse(over)
    assert "x_bounds" not in str(info.value) and "y_bounds" not in str(info.value)


def test_cli_simulate_reports_rms_keys():
    out = subprocess.run(
        [sys.executable, "-m", "ccbook", "simulate", "umr-sine", "--set", "t_final=5", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    metrics = json.loads(out.stdout)["metrics"]
    assert set(metrics["rms"]) == {"e_theta", "e_xy"} and metrics["max_constraint"] < 1


def test_figures_and_explore_panel_draw():
    from ccbook.views.plotting import agg_figure

    case = get_case("umr-sine")
    runs = case.runs({"t_final": 8.0})
    figs = case.figures(data=runs)
    assert sorted(figs) == ["fig38", "fig39", "fig40", "fig41"]
    assert all(f.get_size_inches()[0] <= 8.4 for f in figs.values())
    params = case.parse({"t_final": 5.0, "dt": 0.01})
    fig = agg_figure()
    artists = case.explore_figure(fig, params)
    text = case.explore_render(artists, case.explore_compute(params))
    assert "ζ peak" in text and "certified" not in text and fig.get_size_inches()[0] <= 8.4
    bad = case.explore_compute(case.parse(dict(params, **case.thesis_setting())))
    assert "ζ peak" in case.explore_render(artists, bad) and not bad["design"].certified


def test_falsify_hook_runs_the_cases_own_loop_and_reads_the_errors():
    case = get_case("umr-lemniscate")
    p = case.parse({"t_final": 3.0})
    design = case.design(p)
    model = case.falsify_model(p, design)
    plant = model.plants[0]
    assert type(plant) is type(case.plant(p)) and plant.u_max == (p["v_max"], p["omega_max"])
    law = model.law(p["dt"] / 2)
    assert isinstance(law, type(case.controller(design, p))) and law.dt == p["dt"] / 2
    assert model.level(model.x0[None])[0] == pytest.approx(design.checks["e0_in_safe_set"].value, rel=1e-12)
    starts = model.starts(np.random.default_rng(0), 5)
    assert np.allclose(model.level(starts), 1.0)  # ∂ℰ(R) mapped to poses at t = 0
    traj = case.run(design, p)
    R = design.matrices["R"]
    e = np.column_stack([traj.signals[f"e{i}"] for i in (1, 2, 3)])
    for k in (0, 1000, 2999):  # the monitor's level at t is eᵀRe of the law's errors at t
        assert model.observe(traj.x[k : k + 1], traj.t[k])[0, 0] == pytest.approx(e[k] @ R @ e[k], rel=1e-12)


def test_greedy_slips_raise_the_level_fastest():
    from ccbook.cases.umr._batch import tracking_greedy
    from ccbook.sim._unicycle import error_rates

    case = get_case("umr-sine")
    p = case.parse({})
    design = case.design(p)
    mon, law = case.falsify_model(p, design).monitor, case.controller(design, p)
    R, ref, rng = design.matrices["R"], case.reference(p), np.random.default_rng(4)
    signs = [(a, b) for a in (-1.0, 1.0) for b in (-1.0, 1.0)]
    for t in rng.uniform(0.0, 40.0, 20):
        pose = np.array(ref(t)[:3]) + rng.normal(0.0, 0.005, 3)
        law.reset()
        u = law(t, tuple(pose))
        sig = np.array([law.signals[k] for k in law.signal_names])
        g = np.empty(2)
        tracking_greedy(mon, t, pose, sig, g)
        e = np.array([law.signals[k] for k in ("e1", "e2", "e3")])
        _, _, _, v_d, om_d = ref(t)
        rate = {s: 2 * e @ R @ error_rates(e, u, s, v_d=v_d, omega_d=om_d) for s in signs}
        assert rate[tuple(g)] == pytest.approx(max(rate.values()), abs=1e-12)


def test_falsify_finds_nothing_against_the_certified_default():
    report = falsify("umr-sine", runs=24, seed=3, setting={"t_final": 3.0})
    assert report["certified"] and report["reference"]["runs"] == 4  # 0, 10, 20 and aimed 1
    assert {"level", "state", "input"} <= set(report["violations"])
    assert sum(report["violations"].values()) == 0, report["engine"]["worst"]


def test_falsify_finds_the_violations_of_the_thesis_setting():
    case = get_case("umr-lemniscate")
    report = falsify(case, runs=24, seed=0, setting=dict(case.thesis_setting(), t_final=3.0))
    assert not report["certified"] and "workspace" in report["failed_hypotheses"]
    assert report["violations"]["level"] > 0 and report["violations"]["state"] > 0
    assert report["engine"]["worst"]["level"]["excess"] > 1.0
