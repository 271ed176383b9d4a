"""Case umr-et (chapter 8): certificate, communication, tracking, constraints, Table 4, bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.cases._bench_settings import bench_of
from ccbook.cases.umr_et._runs import update_modes
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.sim._unicycle import Lemniscate
from ccbook.thesis import ch8


@pytest.fixture(scope="module")
def case():
    return get_case("umr-et")


@pytest.fixture(scope="module")
def params(case):
    return case.parse({})


@pytest.fixture(scope="module")
def chain(case, params):
    return case.chain(params)


@pytest.fixture(scope="module")
def run(case, params, chain):
    return case.simulate(params, "switched", chain["design"])


def test_default_is_certified_with_every_hypothesis_named(chain):
    d = chain["design"]
    assert d.certified, d.failures()
    names = set(d.checks)
    for key in (
        "x0_in_safe_set",
        "workspace",
        "e1_bound",
        "wheel_limits",
        "sampled_check",
        "saturated_hold_covered",
        "x0_in_threshold_set",
        "Lemma 8 (72)",
        "Lemma 8 (77)",
        "Lemma 9 (80)",
        "Lemma 9 input_bound",
    ):
        assert key in names
    assert d.scalars["h_bar"] > 10 * d.params["h_min"]


def test_vertices_follow_the_bounds(chain, params):
    model = chain["setting"].model
    b = Lemniscate(params["omega0"]).bounds(params["t_final"])
    rot = (1 + params["d_max"]) * params["omega_max"]
    verts = model.vertex_systems()
    assert np.allclose(sorted(set(np.round(verts[:, 1, 2], 9))), [-rot, rot])
    lo = b["v_min"] * np.sin(params["e1_bar"]) / params["e1_bar"]
    assert np.allclose(sorted(set(np.round(verts[:, 2, 0], 9))), np.round([lo, b["v_max"]], 9))


def test_never_two_updates_closer_than_h_min(run, params):
    traj, m = run
    assert m["min_inter_update"] >= params["h_min"] * (1 - 1e-9)
    assert np.all(np.diff(traj.updates) >= params["h_min"] * (1 - 1e-9))


def test_far_fewer_updates_than_periodic_control(run, params):
    _, m = run
    assert m["updates"] < 0.05 * m["periodic_h_min_updates"]
    assert m["bandwidth_saved"] > 0.95


def test_tracks_keeps_constraints_and_beats_the_experimental_rms(run, params):
    traj, m = run
    assert m["max_constraint"] <= 1.0
    assert m["max_abs_u"][0] <= params["v_max"] and m["max_abs_u"][1] <= params["omega_max"]
    assert m["table4"]["e_xy_m"]["max"] <= chain_radius(params)
    tail = traj.t > 10.0
    ref = Lemniscate(params["omega0"]).pose(traj.t[tail])
    assert np.max(np.hypot(*(ref[:, :2] - traj.x[tail, :2]).T)) < 0.02
    assert m["rms"]["e_xy"] <= ch8.TABLE4["e_xy_m"]["mean"]


def chain_radius(params):
    return min(params["x_max"], params["y_max"]) - 1.0


def test_random_slips_and_larger_h_min(case, params):
    p = dict(params, h_min=0.0012, slips="random", seed=3, t_final=20.0)
    d = case.design(p)
    assert d.certified, d.failures()
    traj, m = case.simulate(p, "switched", d)
    assert m["min_inter_update"] >= 0.0012 * (1 - 1e-9)
    assert m["max_constraint"] <= 1.0 and m["rms"]["e_xy"] <= ch8.TABLE4["e_xy_m"]["mean"]


def test_a_slow_channel_is_where_the_saturated_hold_ends(case, params):
    p = dict(params, h_min=0.005, t_final=10.0)
    d = case.design(p)
    assert d.failures() == ["saturated_hold_covered"]
    assert d.checks["saturated_hold_covered"].value > 1
    _, m = case.simulate(p, "switched", d)
    assert m["min_inter_update"] >= 0.005 * (1 - 1e-9)


def test_thesis_data_cannot_be_certified(case, params):
    p = dict(params, d_max=0.03, pose0=ch8.DATA["pose0"], e1_bar=1.8)
    with pytest.raises(InfeasibleDesign, match="Lemma 7"):
        case.design(p)


def test_printed_reference_bounds_are_those_of_omega0_0_2():
    printed = (ch8.DATA["omega_d_bar"], ch8.DATA["v_d_min"], ch8.DATA["v_d_max"])
    for w0, match in ((0.2, True), (0.15, False)):
        b = Lemniscate(w0).bounds()
        got = (b["omega_max"], b["v_min"], b["v_max"])
        assert np.allclose(got, printed, atol=2e-4) is match


@pytest.mark.parametrize(
    "key, value",
    [("v_max", 0.0), ("v_max", 0.3), ("d_max", 1.0), ("x_max", 1.0), ("omega_max", 0.5), ("dt", 0.005)],
)
def test_bad_input(case, key, value):
    with pytest.raises(InvalidInput, match=key):
        case.parse({key: value})


def test_cli_metrics():
    out = subprocess.run(
        [sys.executable, "-m", "ccbook", "simulate", "umr-et", "--set", "t_final=10", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    m = json.loads(out.stdout)
    m = m.get("metrics", m)
    for key in ("updates", "min_inter_update", "max_constraint", "max_abs_u", "u_max"):
        assert key in m
    assert set(m["rms"]) >= {"e_theta", "e_xy"}


def test_lemma8_bound_covers_h_min_and_fails_beyond(case, params):
    h8, solves = case.lemma8_bound(params)
    assert params["h_min"] <= h8 < 0.5 and solves >= 2
    d = case.design(dict(params, h_min=min(0.45, 1.5 * h8), dt=0.001))
    assert not d.checks["Lemma 8 (72)"].passed and not d.certified


def test_wheel_held_variant_respects_h_min(case, params, chain):
    traj, m = case.simulate(dict(params, t_final=10.0), "switched-wheels", chain["design"])
    assert m["min_inter_update"] >= params["h_min"] * (1 - 1e-9)
    assert m["max_constraint"] <= 1.0


def test_falsify_hook_finds_no_violation(case, params, chain):
    from ccbook.studies.falsification import falsify

    p = dict(params, t_final=5.0)
    out = falsify(case, runs=24, seed=2, setting=p, design=chain["design"])
    assert set(out["violations"]) >= {"level", "state", "input", "h_min"}
    assert sum(out["violations"].values()) == 0, out["violations"]


def test_falsify_hook_is_the_error_plant_at_the_corners_under_the_switched_kernel(case, params, chain):
    from ccbook.methods.sampled._trigger import SwitchedSampler
    from ccbook.sim._unicycle import error_rates
    from ccbook.sim.plants._unicycle import TrackingErrorPlant

    d = chain["design"]
    model = case.falsify_model(params, d)
    sc = d.scalars
    corners = {
        (v, w) for v in (sc["v_d_min"], sc["v_d_max"]) for w in (-sc["omega_d_bar"], sc["omega_d_bar"])
    }
    assert set(model.thetas) == corners and all(isinstance(p, TrackingErrorPlant) for p in model.plants)
    assert isinstance(model.law(params["dt"]), SwitchedSampler) and model.h_min == params["h_min"]
    e0 = case.initial_error(params)
    assert model.level(e0[None])[0] == pytest.approx(e0 @ d.matrices["R"] @ e0)
    plant, tau, slip = model.plants[0], (0.01, -0.02), (0.004, -0.003)
    v_d, om_d = model.thetas[0]
    wheels = (v_d * np.cos(e0[0]) - tau[1], om_d - tau[0])  # (100), inside the wheel limits here
    assert plant(0.0, tuple(e0), tau, slip) == pytest.approx(
        tuple(error_rates(e0, wheels, slip, v_d=v_d, omega_d=om_d)), abs=1e-15
    )


def test_falsify_finds_the_input_violations_of_the_printed_forms(case):
    from ccbook.studies.falsification import falsify

    thesis = {"form": "thesis", "kappa2": 0.001, "gamma3": 200.0, "p_ratio": 1.2, "t_final": 5.0}
    out = falsify(case, runs=24, seed=0, setting=thesis)
    assert not out["certified"] and "Lemma 9 input_bound" in out["failed_hypotheses"]
    assert out["violations"]["input"] > 0 and out["engine"]["worst"]["input"]["excess"] > 1.0


def test_threshold_surface_lies_in_the_threshold_set(chain):
    from ccbook.cases.umr_et._batch import threshold_surface
    from ccbook.methods.sampled._trigger import threshold_level

    d = chain["design"]
    pts = threshold_surface(d.matrices["R"], d.scalars["varepsilon"], np.random.default_rng(0), 50)
    levels = [threshold_level(d.matrices["R"], d.scalars["varepsilon"], x) for x in pts]
    assert max(levels) <= 1 + 1e-6 and min(levels) >= 1 - 1e-3


def test_saturated_hold_needs_the_channel(case, params):
    d = case.design(dict(params, hold_scale=3.0))
    assert d.feasible and not d.checks["saturated_hold_covered"].passed and not d.certified


def test_the_panels_warm_search_gives_the_clis_certified_h_bar(case, params, chain):
    """Lemma 9 from the panel's last h̄ (explore_compute) and cold (design) agree; h̄ + tol fails."""
    cold = chain["design"]
    lemma9 = case.problem(params, "valid").lemma9
    base = lemma9.values(
        chain["model_P"].vertex_systems(),
        chain["lemma7"].matrices["X2"],
        params["kappa2"],
        gamma3=params["gamma3"],
        epsilon=params["epsilon"],
        w_max=chain["setting"].model.w_max,
        u_max=chain["setting"].limits,
    )
    h_bar, h_fail = cold.scalars["h_bar"], cold.scalars["lemma9_h_fail"]
    assert np.isnan(cold.scalars["lemma9_start"]) and h_fail == pytest.approx(h_bar + params["tol"])
    assert lemma9.test(h_bar, base)[1] is not None and lemma9.test(h_fail, base)[1] is None
    for start in (params["h_min"], h_bar, 0.2):
        warm = case.chain(params, start=start)["design"]
        assert warm.certified, warm.failures()
        assert warm.scalars["h_bar"] == h_bar and warm.scalars["lemma9_start"] == start
    fresh = get_case("umr-et")
    first = fresh.explore_compute(params)["design"]
    again = fresh.explore_compute(params)["design"]
    assert first.scalars["h_bar"] == again.scalars["h_bar"] == h_bar
    assert again.scalars["lemma9_start"] == h_bar and again.scalars["lemma9_tests"] == 2


def test_bench_reports_the_panels_design_time_and_solves(case):
    bench = bench_of("umr-et")
    settings = [case.parse(s) for s in bench.settings]
    row = bench.extra(case, settings, 2)
    assert row["panel_chain_ms"] > 0 and row["panel_lemma9_solves"] == 2  # both settings share h̄


@pytest.fixture(scope="module")
def outside_run(case, params):
    p = case.parse(dict(params, pose0=case.outside_start))
    d = case.design(p)
    return p, d, *case.simulate(p, "switched", d)


def test_a_start_outside_the_switching_set_runs_both_modes(outside_run):
    p, d, traj, m = outside_run
    e0 = get_case("umr-et").initial_error(p)
    assert d.certified, d.failures()
    assert e0 @ d.matrices["P"] @ e0 > 1.0  # outside ℰ(P), inside ℰ(R) − ℰ(R_s) (x0_in_threshold_set)
    counts = m["update_counts"]
    assert counts["event"] > 0 and counts["periodic"] > 0
    assert counts["event"] + counts["periodic"] == m["updates"]
    first_periodic = traj.updates[list(update_modes(traj)).index(1)]
    assert np.all(update_modes(traj)[traj.updates > first_periodic] == 1)
    assert np.all(np.diff(traj.updates) >= p["h_min"] * (1 - 1e-9))


def test_the_default_start_lies_in_the_switching_set(run, chain, case, params):
    e0 = case.initial_error(params)
    assert e0 @ chain["design"].matrices["P"] @ e0 <= 1.0
    counts = run[1]["update_counts"]
    assert counts["event"] == 0 and counts["periodic"] == run[1]["updates"]  # rule (73) never acts


def test_printed_gains_from_the_thesis_start_are_not_certified(case, params):
    p = case.parse(dict(params, **case.thesis_start()))
    d = case.printed_design(p)
    assert not d.certified and "x0_in_safe_set" in d.failures()
    assert d.scalars["h_bar"] == ch8.LEMMA9["h_bar"]
    traj, m = case.simulate(p, "switched", d)
    assert m["update_counts"]["event"] > 0 and m["update_counts"]["periodic"] > 0
    assert np.all(np.diff(traj.updates) >= p["h_min"] * (1 - 1e-9))


def test_no_lemma7_at_d_max_0_01_has_a_checked_certificate(case, params):
    cert = case.lemma_certificate(dict(params, d_max=0.01))
    assert cert.proof and cert.b_dot_z < 0 and cert.radius > 1e6
    assert not case.lemma_certificate(params).proof


def test_the_printed_79_has_no_solution_at_h_min_with_a_checked_certificate(case, params):
    for eps in (params["epsilon"], ch8.LEMMA9["epsilon"]):
        assert case.lemma_certificate(dict(params, epsilon=eps, form="thesis"), "lemma9").proof
    with pytest.raises(InvalidInput, match="lemma"):
        case.lemma_certificate(params, "lemma8")


def test_figure_45_draws_the_threshold_set_inside_the_projected_safe_set(case, params):
    p = case.parse(dict(params, **case.thesis_start()))
    d = case.printed_design(p)
    traj, _ = case.simulate(p, "switched", d)
    fig = case.figures(p, data=dict(design=d, traj=traj, setting=p))["fig45"]
    (line,) = [ln for ln in fig.axes[0].get_lines() if ln.get_label().startswith("ℰ(R) − ℰ(R_s)")]
    edge = line.get_xydata()
    R2 = np.linalg.inv(np.linalg.inv(d.matrices["R"])[1:, 1:])
    radius = 1.0 / np.sqrt(d.matrices["R_s"][0, 0])
    ang = np.linspace(0.0, 2 * np.pi, 90, endpoint=False)
    ball = radius * np.column_stack([np.cos(ang), np.sin(ang)])
    shifted = edge[:, None, :] + ball[None, :, :]
    assert edge.shape[0] > 50
    assert np.einsum("mki,ij,mkj->mk", shifted, R2, shifted).max() <= 1.0 + 1e-6
