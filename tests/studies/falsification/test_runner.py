"""The falsification harness: no violation of certified designs, violations of uncertified ones found."""

import dataclasses
import json

import numpy as np
import pytest

from ccbook import falsify, get_case
from ccbook.cli import main
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.studies.falsification._runner import integrate
from ccbook.studies.falsification._scenarios import DIST_KINDS, START_KINDS, draw

#: a certified setting of et-example (the defaults are not certified: see test_et_example)
ET_CERTIFIED = {
    "input_bound": True,
    "u_max": 4.0,
    "lpv_scale": 0.7,
    "h_min": 0.01,
    "kappa1": 0.2,
    "gamma2": 10.0,
    "w_max": 0.1,
    "gamma": 0.1,
}


def _clean(report):
    assert report["certified"], report["failed_hypotheses"]
    assert sum(report["violations"].values()) == 0, report["engine"]["worst"]


@pytest.mark.parametrize(
    "name, params",
    [
        ("saturation-demo", {"t_final": 3.0}),
        ("pendulum", {"t_final": 2.0}),
        ("et-example", dict(ET_CERTIFIED, t_final=2.0)),
    ],
)
def test_no_violation_of_a_certified_design_at_its_defaults(name, params):
    report = falsify(name, runs=30, seed=11, setting=params)
    _clean(report)
    assert report["engine"]["runs"] == 30 and report["reference"]["runs"] == 4  # 0, 10, 20 and aimed 1
    kinds = {"level", "state", "input"} | ({"h_min"} if name == "et-example" else set())
    assert kinds <= set(report["violations"])


def test_no_violation_at_random_slider_settings():
    rng = np.random.default_rng(5)
    case, tried = get_case("pendulum"), 0
    for _ in range(8):  # settings without a design are skipped; at least two must be attacked
        setting = {
            "u_max": float(rng.uniform(6.0, 8.0)),
            "w_bar": float(rng.uniform(1.0, 4.0)),
            "delta_p": float(rng.uniform(-0.3, 0.3)),
            "r": float(rng.uniform(-0.3, 0.3)),
            "t_final": 1.5,
        }
        try:
            report = falsify(case, runs=20, seed=int(rng.integers(1000)), setting=setting)
        except InfeasibleDesign:
            continue
        _clean(report)
        tried += 1
        if tried == 2:
            break
    assert tried == 2
    demo = get_case("saturation-demo")
    _clean(falsify(demo, runs=20, seed=2, setting={"u_max": float(rng.uniform(0.8, 2.5)), "t_final": 2.0}))


def test_finds_the_violations_of_an_uncertified_design():
    # the printed form of (23a) with an unmatched D (w also in ẋ1): solved, not certified
    report = falsify("pendulum", runs=30, seed=0, setting={"form": "thesis", "D": "0.3,1", "t_final": 4.0})
    assert not report["certified"] and "matching_condition" in report["failed_hypotheses"]
    assert report["violations"]["level"] > 0 and report["engine"]["worst"]["level"]["excess"] > 0.05
    worst = report["engine"]["worst"]["level"]
    again = falsify("pendulum", replay=worst["id"], setting={"form": "thesis", "D": "0.3,1", "t_final": 4.0})
    assert again["runs"] == 1 and again["engine"]["worst"]["level"]["excess"] == pytest.approx(
        worst["excess"]
    )


def test_finds_the_exits_of_a_sampled_law_held_beyond_its_certificate():
    """et-example's rule (73) with h_min = 0.6 s (Lemma 8 covers 0.05): runs leave ℰ(R) and diverge."""
    case = get_case("et-example")
    params = case.parse({"t_final": 4.0})
    design = case.design(params)
    model = case.falsify_model(params, design)
    slow = dict(params, h_min=0.6, h_max=0.7)  # a setting the case admits (h_max above h_min)
    held = dataclasses.replace(model, law=lambda step: case.controller(design, slow, "event"))
    out = integrate(held, draw(held, 0, np.arange(30)))
    assert np.sum(out.level > 1.0) > 10 and out.diverged.any()
    assert out.gap.min() >= 0.6 - 1e-9
    same = integrate(model, draw(model, 0, np.arange(30)))  # the case's own law (68) keeps ℰ(R)
    assert same.level.max() <= 1.0 and not same.diverged.any()


def test_vectorised_engine_matches_the_case_engine():
    case = get_case("pendulum")
    params = case.parse({"t_final": 1.0})
    design = case.design(params)
    model = case.falsify_model(params, design)
    sc = draw(model, 0, np.arange(8))
    out = integrate(model, sc)
    for row in range(8):
        if DIST_KINDS[sc.dist[row]] not in ("constant+", "constant-"):
            continue
        from ccbook.sim._disturbances import Constant

        w = Constant([float(sc.sign0[row, 0]) * params["w_bar"]])
        setting = dict(params, delta_p=float(sc.theta[row, 0]))
        traj = case.run(design, setting, sc.X0[row], controller="ism", disturbance=w)
        level = np.einsum("ij,jk,ik->i", traj.x, design.matrices["R"], traj.x).max()
        assert out.level[row] == pytest.approx(level, rel=1e-9, abs=1e-12)


def test_scenarios_cover_every_kind_and_replay_is_independent_of_the_run_count():
    case = get_case("pendulum")
    params = case.parse({})
    model = case.falsify_model(params, case.design(params))
    sc = draw(model, 4, np.arange(30))
    assert set(sc.start) == set(range(len(START_KINDS))) and set(sc.dist) == set(range(len(DIST_KINDS)))
    boundary = sc.start == START_KINDS.index("boundary")
    assert np.allclose(model.level(sc.X0[boundary]), 1.0)
    extreme = sc.start == START_KINDS.index("extreme")
    assert np.all(model.level(sc.X0[extreme]) <= 1 + 1e-9) and np.all(
        model.constraint(sc.X0[extreme]) <= 1 + 1e-9
    )
    one = draw(model, 4, [17])
    assert np.array_equal(one.X0[0], sc.X0[17]) and np.array_equal(one.switch[0], sc.switch[17])


def test_bad_arguments_and_the_command_line(capsys):
    for kwargs in ({"runs": 0}, {"runs": 2.5}, {"seed": -1}, {"replay": "x"}, {"reference_share": 2.0}):
        with pytest.raises(InvalidInput):
            falsify("saturation-demo", **kwargs)
    assert main(["falsify", "saturation-demo", "--runs", "6", "--set", "t_final=1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out, parse_constant=lambda c: pytest.fail(f"not strict JSON: {c}"))
    assert out["case"] == "saturation-demo" and out["certified"] and out["runs"] == 6
    assert main(["falsify", "saturation-demo", "--runs", "6", "--set", "t_final=1"]) == 0
    text = capsys.readouterr().out
    assert "NO VIOLATION" in text and "tolerances" in text
    assert main(["falsify", "pendulum", "--runs", "0"]) == 2
