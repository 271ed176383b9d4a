"""The falsification hook of ip-example: nothing against the certified design, the violations of
designs that are not certified (or of a disturbance beyond the bounds the predictor assumes) found."""

import json
from dataclasses import replace

import numpy as np
import pytest

from ccbook import falsify, get_case
from ccbook.cli import main
from ccbook.errors import InvalidInput
from ccbook.methods.interval.certificate import invariance_checks
from ccbook.methods.interval.safe_set import interval_faces
from ccbook.sim.disturbances import Constant
from ccbook.studies.falsification.runner import integrate
from ccbook.studies.falsification.scenarios import DIST_KINDS, START_KINDS, draw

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
    report = falsify(case, runs=30, seed=3, params={"t_final": 1.5}, design=design)
    assert report["certified"], report["failed_hypotheses"]
    assert KINDS <= set(report["violations"]) and sum(report["violations"].values()) == 0
    assert report["engine"]["runs"] == 30 and report["reference"]["runs"] == 3
    worst = report["engine"]["worst"]
    # the attack is tight: runs start on ∂ℛ with x(0) at a vertex of its interval, the MPC uses all of u_max
    assert worst["level"]["excess"] == pytest.approx(0.0, abs=1e-12)
    assert worst["enclosure"]["excess"] == pytest.approx(0.0, abs=1e-12)
    assert -1e-6 < worst["input"]["excess"] <= 0.0
    assert -0.05 < worst["state"]["excess"] <= 0.0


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


def test_bounded_and_bad_starts_refused(case, setting):
    _, design, model = setting
    law = model.controller(2, 1e-3)
    X = np.tile(model.x0, (2, 1))
    X[1, 2:6] = [4.0, 4.0, 6.0, 6.0]  # outside ℛ and not the design's z0: no certified hand-over from it
    with pytest.raises(InvalidInput, match="z0"):
        law.reset(X)
    with pytest.raises(InvalidInput, match="t_final"):
        case.falsify_model(case.parse({"t_final": 2000.0}), design)


def test_rates_are_the_plant_and_the_predictor(case, setting):
    params, _, model = setting
    rng = np.random.default_rng(0)
    X, U, W = rng.normal(size=(20, 10)) * 4, rng.normal(size=(20, 1)) * 5, rng.uniform(-1, 1, (20, 1))
    out = model.rhs(X, U, W * model.w_max, np.zeros((20, 0)))
    plant, ip = case.plant(params), case.predictor(params)
    uc = np.clip(U, -params["u_max"], params["u_max"])
    w = 0.5 * (params["w_lo"] + params["w_hi"]) + W * model.w_max
    for row in range(20):
        assert out[row, :2] == pytest.approx(plant(0.0, tuple(X[row, :2]), tuple(uc[row]), tuple(w[row])))
    assert np.allclose(out[:, 2:6], ip.velocity(X[:, 2:6], uc)) and np.all(out[:, 6:] == 0.0)
    assert model.w_max == pytest.approx(0.5 * (params["w_hi"] - params["w_lo"]))


def test_vectorised_loop_matches_the_case_engine(case, setting):
    params, design, model = setting
    sc = draw(model, 0, np.arange(15))
    out = integrate(model, sc)
    dt, steps = params["dt"], int(round(params["t_final"] / params["dt"]))
    for row in (0, 3):  # from (x0, z0) under w = w̄ and w = w̲: the MPC phase, the hand-over, (37)
        assert START_KINDS[sc.start[row]] == "x0" and DIST_KINDS[sc.dist[row]].startswith("constant")
        value = params["w_hi"] if sc.sign0[row, 0] > 0 else params["w_lo"]
        law = case.controller(design, params, "switched")
        traj = case.run(design, params, controller=law, disturbance=Constant([value]))
        lo = np.column_stack([traj.signals["x_lo1"], traj.signals["x_lo2"]])
        hi = np.column_stack([traj.signals["x_hi1"], traj.signals["x_hi2"]])
        law, X = model.controller(1, dt), sc.X0[row : row + 1].copy()
        law.reset(X)
        W = np.array([[value - 0.5 * (params["w_lo"] + params["w_hi"])]])
        for k in range(steps):
            new = law.jump(k * dt, X)
            X = X if new is None else new
            assert np.allclose(X[0, :2], traj.x[k], rtol=0, atol=1e-11)
            assert np.allclose(X[0, 2:6], np.r_[lo[k], hi[k]], rtol=0, atol=1e-11)
            X = X + dt * model.rhs(X, law(k * dt, X), W, None)
        assert out.input[row] == pytest.approx(np.abs(traj.u).max() / params["u_max"], rel=1e-12)
        assert out.extra["enclosure"][row] <= 1.0


def test_a_disturbance_beyond_its_bounds_breaks_the_enclosure(setting):
    _, _, model = setting
    sc = draw(model, 0, np.arange(30))
    honest = integrate(model, sc)
    assert np.all(honest.extra["enclosure"] <= 1.0 + 1e-9)
    inflated = replace(
        model, w_max=5.0 * model.w_max
    )  # w in [−0.95, 1.05], the predictor assumes [−0.15, 0.25]
    out = integrate(inflated, draw(inflated, 0, np.arange(30)))
    escaped = out.extra["enclosure"] > 1.0 + 1e-9
    assert escaped.sum() >= 3 and out.extra["enclosure"].max() > 1.01
    assert np.array_equal(out.level, honest.level)  # the predictor never sees w


def test_finds_the_interval_leaving_the_box_when_the_handover_fails(case):
    params = {"z0": "3.2,3.2,6.98,6.9", "t_final": 0.3}
    design = case.design(case.parse(params))
    report = falsify(case, runs=15, seed=0, params=params, design=design)
    assert not report["certified"] and report["failed_hypotheses"] == ["mpc_phase_in_constraints"]
    worst = report["engine"]["worst"]["state"]
    assert report["violations"]["state"] >= 3 and worst["excess"] > 0.005 and worst["start"] == "x0"
    again = falsify(case, replay=worst["id"], params=params, design=design)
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
    report = falsify(case, runs=30, seed=0, params={"t_final": 0.6}, design=shrunk)
    assert report["violations"]["level"] >= 5 and report["engine"]["worst"]["level"]["excess"] > 0.2
    assert report["violations"]["state"] == report["violations"]["enclosure"] == 0


def test_finds_the_violations_of_the_printed_form(case):
    report = falsify(case, runs=15, seed=0, params={"form": "thesis", "t_final": 0.3})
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
