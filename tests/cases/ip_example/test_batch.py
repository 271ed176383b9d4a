"""The falsification hook of ip-example: nothing against the certified design, the violations of
designs that are not certified (or of a disturbance beyond the bounds the predictor assumes) found."""

import json
from dataclasses import replace

import numpy as np
import pytest

from ccbook import falsify, get_case
from ccbook.cli import main
from ccbook.errors import InvalidInput
from ccbook.loops import simulate
from ccbook.methods.interval._certificate import invariance_checks
from ccbook.methods.interval._safe_set import interval_faces
from ccbook.sim._disturbances import Constant
from ccbook.studies.falsification._runner import integrate
from ccbook.studies.falsification._scenarios import DIST_KINDS, START_KINDS, draw

KINDS = {"level", "state", "input", "enclosure"}


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def setting(case):
    params = case.parse({"t_final": 1.5})
    design = case.design(params)
    return params, design, case.falsify_model(params, design)


def test_no_violation_of_the_certified_design(case, setting):
    params, design, _ = setting
    report = falsify(case, runs=30, seed=3, setting={"t_final": 1.5}, design=design)
    assert report["certified"], report["failed_hypotheses"]
    assert KINDS <= set(report["violations"]) and sum(report["violations"].values()) == 0
    assert report["engine"]["runs"] == 30 and report["reference"]["runs"] == 4  # 0, 10, 20 and aimed 1
    worst = report["engine"]["worst"]
    # the attack is tight: runs start on ∂ℛ with x(0) at a vertex of its interval, the MPC uses all of u_max
    assert worst["level"]["excess"] == pytest.approx(0.0, abs=1e-12)
    assert worst["enclosure"]["excess"] == pytest.approx(0.0, abs=1e-12)
    assert -1e-6 < worst["input"]["excess"] <= 0.0
    assert -0.05 < worst["state"]["excess"] <= 0.0


@pytest.mark.parametrize("h", [0.1, 0.3, 0.5])
def test_no_violation_of_the_certified_design_at_the_thesis_periods(case, h):
    params = {"h": h, "t_final": 1.5}
    report = falsify(case, runs=15, seed=1, setting=params)
    assert report["certified"], report["failed_hypotheses"]
    assert KINDS <= set(report["violations"]) and sum(report["violations"].values()) == 0
    assert report["engine"]["worst"]["level"]["excess"] == pytest.approx(0.0, abs=1e-12)


def test_starts_on_the_boundary_of_the_safe_set_in_both_coordinates(setting):
    params, design, model = setting
    sc = draw(model, 7, np.arange(30))
    n, R = 2, design.matrices["R"]
    boundary = sc.start == START_KINDS.index("boundary")
    X = sc.X0[boundary]
    x, z, held = X[:, :n], X[:, n : 3 * n], X[:, 3 * n :]
    assert np.allclose(np.einsum("ij,jk,ik->i", z, R, z), 1.0) and np.array_equal(z, held)
    assert np.all(z[:, :n] <= z[:, n:]) and np.all((x >= z[:, :n]) & (x <= z[:, n:]))
    on_face = np.any(np.isclose(x, z[:, :n]) | np.isclose(x, z[:, n:]), axis=1)
    assert on_face.all() and np.allclose(model.level(X), 1.0)
    start = sc.X0[sc.start == START_KINDS.index("x0")][0]
    assert np.array_equal(start[:n], params["x0"]) and np.array_equal(start[n : 3 * n], params["z0"])
    assert np.all(start[3 * n :] == 0.0)  # z0 ∉ ℛ: no invariance to check before the hand-over


def test_bounded_horizon_and_step(case, setting):
    _, design, model = setting
    with pytest.raises(InvalidInput, match="t_final"):
        case.falsify_model(case.parse({"t_final": 2000.0}), design)
    with pytest.raises(InvalidInput, match="dt"):
        model.law(0.3e-3)  # h = 0.2 is no multiple of it


def test_rates_are_the_plant_and_the_predictor(case, setting):
    params, _, model = setting
    rng = np.random.default_rng(0)
    X, U, W = rng.normal(size=(20, 10)) * 4, rng.normal(size=(20, 1)) * 5, rng.uniform(-1, 1, (20, 1))
    plant, ip = case.plant(params), case.predictor(params)
    (pair,) = model.plants
    for x, u, w in zip(X, U, W):
        rates = np.array(pair(0.0, tuple(x), tuple(u), tuple(w)))
        assert tuple(rates[:2]) == plant(0.0, tuple(x[:2]), tuple(u), tuple(w))
        np.testing.assert_allclose(rates[2:6], ip.velocity(x[2:6], u), rtol=1e-13, atol=1e-13)
        assert np.all(rates[6:] == 0.0)
    assert model.w_bound == pytest.approx([0.5 * (params["w_hi"] - params["w_lo"])])
    assert model.w_offset == pytest.approx([0.5 * (params["w_hi"] + params["w_lo"])])


def test_batch_law_on_the_carried_interval_is_the_case_run(case, setting):
    params, design, model = setting
    sc = draw(model, 0, np.arange(15))
    out = integrate(model, sc)
    for row in (0, 3):  # from (x0, z0) under w = w̄ and w = w̲: the MPC phase, the hand-over, (37)
        assert START_KINDS[sc.start[row]] == "x0" and DIST_KINDS[sc.dist[row]].startswith("constant")
        value = params["w_hi"] if sc.sign0[row, 0] > 0 else params["w_lo"]
        law = case.controller(design, params, "switched")
        traj = case.run(design, params, controller=law, disturbance=Constant([value]))
        log = law.log
        # the harness's plant and law, through the single-run loop (it calls the jump)
        carried = simulate(
            model.plants[0],
            model.law(params["dt"]),
            sc.X0[row],
            t_final=params["t_final"],
            dt=params["dt"],
            disturbance=Constant([value]),
        )
        np.testing.assert_array_equal(carried.x[:, :2], traj.x)  # the same plant steps under the same inputs
        np.testing.assert_array_equal(carried.u, traj.u)
        interval = np.column_stack([traj.signals[k] for k in ("x_lo1", "x_lo2", "x_hi1", "x_hi2")])
        # between samples (at a sample the state is recorded before the restart, the signal after it),
        # integrated with the step dt (the case's law with t_k − t_{k−1}): equal to rounding
        between = np.ones(traj.t.size, bool)
        between[np.rint(traj.updates / params["dt"]).astype(int)] = False
        between[-1] = False
        np.testing.assert_allclose(carried.x[between, 2:6], interval[between], rtol=0, atol=1e-11)
        steps = np.rint(np.array(log["t"]) / params["dt"]).astype(int)  # the samples; ℛ entered at the 5th
        assert log["mode"][:5] == [0.0, 0.0, 0.0, 0.0, 1.0] and np.all(carried.x[: steps[4] + 1, 6:] == 0.0)
        for k in range(4, len(steps)):  # then ẑ_R = ẑ_k over every period
            np.testing.assert_array_equal(carried.x[steps[k] + 1, 6:], log["z"][k])
        commanded = np.abs(traj.signals["u_hat1"]).max() / params["u_max"]
        assert out.input[row] == pytest.approx(commanded, rel=1e-12)
        assert out.extra["enclosure"][row] <= 1.0


def test_a_disturbance_beyond_its_bounds_breaks_the_enclosure(setting):
    _, _, model = setting
    sc = draw(model, 0, np.arange(30))
    honest = integrate(model, sc)
    assert np.all(honest.extra["enclosure"] <= 1.0 + 1e-9)
    # w in [−0.95, 1.05], the predictor assumes [−0.15, 0.25]
    inflated = replace(model, w_bound=5.0 * model.w_bound)
    out = integrate(inflated, draw(inflated, 0, np.arange(30)))
    escaped = out.extra["enclosure"] > 1.0 + 1e-9
    assert escaped.sum() >= 3 and out.extra["enclosure"].max() > 1.01
    assert np.array_equal(out.level, honest.level)  # the predictor never sees w


def test_finds_the_interval_leaving_the_box_when_the_handover_fails(case):
    params = {"z0": "3.2,3.2,6.98,6.9", "t_final": 0.3}
    design = case.design(case.parse(params))
    report = falsify(case, runs=15, seed=0, setting=params, design=design)
    assert not report["certified"] and report["failed_hypotheses"] == ["mpc_phase_in_constraints"]
    worst = report["engine"]["worst"]["state"]
    assert report["violations"]["state"] >= 3 and worst["excess"] > 0.005 and worst["start"] == "x0"
    again = falsify(case, replay=worst["id"], setting=params, design=design)
    assert again["engine"]["worst"]["state"]["excess"] == pytest.approx(worst["excess"])


def test_finds_the_predictor_leaving_a_safe_set_that_is_not_invariant(case, setting):
    params, design, _ = setting
    m = dict(design.matrices)  # the certified gains with ℛ shrunk to a tenth of its size
    m["X1"], m["P"], m["R"] = 0.01 * m["X1"], m["P"] / 0.01, m["R"] / 0.01
    checks, _ = invariance_checks(
        case.sampled(params), m, faces=interval_faces(case.polytope(params)), level=1
    )
    shrunk = replace(design, matrices=m, checks={**design.checks, **checks})
    assert shrunk.failures() == ["per_piece_worst_level"]
    report = falsify(case, runs=30, seed=0, setting={"t_final": 0.6}, design=shrunk)
    assert report["violations"]["level"] >= 5 and report["engine"]["worst"]["level"]["excess"] > 0.2
    assert report["violations"]["state"] == report["violations"]["enclosure"] == 0


def test_finds_the_violations_of_the_printed_form(case):
    report = falsify(case, runs=15, seed=0, setting={"form": "thesis", "t_final": 0.3})
    assert not report["certified"] and "safe_set_in_constraints" in report["failed_hypotheses"]
    assert report["violations"]["state"] > 0 and report["violations"]["input"] > 0
    assert report["engine"]["worst"]["state"]["excess"] > 1.0


def test_command_line(capsys):
    assert main(["falsify", "ip-example", "--runs", "3", "--set", "t_final=0.25", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["case"] == "ip-example" and out["certified"] and out["violations"]["enclosure"] == 0
    assert out["tolerances"]["enclosure"] == 1e-9
    edge = ["--set", "z0=3.2,3.2,6.98,6.9", "--set", "t_final=0.25"]
    assert main(["falsify", "ip-example", "--runs", "3", *edge]) == 4
    assert "VIOLATION" in capsys.readouterr().out
