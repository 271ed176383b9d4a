"""The refinement rule of the harness: dt/8, dt/16, the ideal-sliding reference, the held-input reference."""

import dataclasses

import numpy as np
import pytest

from ccbook import falsify, get_case
from ccbook.studies.falsification import _refine as rule
from ccbook.studies.falsification import _sliding as sliding
from ccbook.studies.falsification._harness import _excess, _violations
from ccbook.studies.falsification._held import held_report
from ccbook.studies.falsification._runner import integrate
from ccbook.studies.falsification._scenarios import draw
from tests.studies.falsification.test_runner import ET_CERTIFIED


def _flagged(model, sc):
    out = integrate(model, sc)
    viol = _violations(_excess(model, out))
    return out, viol, np.flatnonzero(viol["level"] | viol["state"] | viol["input"])


def test_chattering_of_the_sign_law_is_dismissed_by_its_ideal_sliding():
    """Pendulum D = (0, 2), run 0:118: a first-step overshoot of 8.5e-4 that shrinks too slowly for the
    dt ladder; in ideal sliding (the equivalent control) the run stays on level 1."""
    report = falsify("pendulum", replay="0:118", setting={"D": "0,2", "t_final": 1.0}, reference_share=0)
    engine = report["engine"]
    assert report["certified"] and sum(report["violations"].values()) == 0
    assert engine["chattering"]["level"] == 1 and engine["integration"]["level"] == 0
    (run,) = engine["dismissed"]["runs"]
    assert run["rule"] == "ideal sliding" and run["excess_at_dt_over"]["1"] > 5e-4
    assert run["excess_at_dt_over"]["16"] < run["excess_at_dt_over"]["1"]
    (ideal,) = engine["ideal_sliding"]
    assert ideal["sliding_exists"] and ideal["level"] <= 1.0 + rule.IDEAL_TOL
    assert ideal["max_ueq_over_rho"] < 1.0 and ideal["residual"] < 1e-9


def test_an_ideal_sliding_run_out_of_its_budget_names_the_limit_and_keeps_the_alarm(monkeypatch):
    monkeypatch.setattr(sliding, "MAX_EVALUATIONS", 50)
    report = falsify("pendulum", replay="0:118", setting={"D": "0,2", "t_final": 1.0}, reference_share=0)
    (ideal,) = report["engine"]["ideal_sliding"]
    assert not ideal["sliding_exists"] and "MAX_EVALUATIONS = 50" in ideal["error"]
    assert report["violations"]["level"] == 1


def test_a_real_exit_is_kept_when_the_disturbance_exceeds_the_design_bound():
    """The design for w̄ attacked with 3 w̄: u_eq exceeds ρ and the actuator, the runs stay violations."""
    case = get_case("pendulum")
    setting = case.parse({"D": "0,2", "t_final": 1.0})
    model = case.falsify_model(setting, case.design(setting))
    loud = dataclasses.replace(model, w_bound=model.w_bound * 3)
    sc = draw(loud, 0, np.arange(6))
    out, viol, flagged = _flagged(loud, sc)
    assert flagged.size == 6
    verdicts = rule.refine(loud, sc, flagged, "euler", viol, out)
    assert not verdicts["level"].dismissed().any()
    assert len(verdicts["level"].ideal) == 6
    assert all(
        not r["sliding_exists"] and r["max_ueq_over_rho"] > 1.0 for r in verdicts["level"].ideal.values()
    )


def test_a_real_exit_of_an_uncertified_design_is_kept_although_sliding_exists():
    """The printed (23a) with w unmatched (D = (0.3, 1)): ideal sliding exists and leaves ℰ(R)."""
    report = falsify("pendulum", runs=12, seed=0, setting={"form": "thesis", "D": "0.3,1", "t_final": 2.0})
    engine = report["engine"]
    assert not report["certified"] and engine["violations"]["level"] > 0
    assert engine["chattering"]["level"] == 0
    kept = {r["id"] for r in engine["violating_runs"] if "level" in r["kinds"]}
    for run in engine[
        "ideal_sliding"
    ]:  # examined (its excess shrank a little), and it leaves in ideal sliding
        assert run["id"] in kept and run["level"] > 1.0 + rule.IDEAL_TOL


def test_the_dt8_dt16_step_dismisses_an_excess_that_becomes_first_order_late(monkeypatch):
    """omr run 0:1312 (bang-bang): e(dt), e(dt/2), e(dt/4) fail the Richardson test, e(dt/4 … dt/16) pass."""
    params = {"t_final": 0.5}
    report = falsify("omr", replay="0:1312", setting=params, reference_share=0)
    (run,) = report["engine"]["dismissed"]["runs"]
    e = [run["excess_at_dt_over"][k] for k in ("1", "2", "4", "8", "16")]
    assert run["rule"] == "dt/8, dt/16" and sum(report["violations"].values()) == 0
    assert 2 * e[2] - e[1] > rule.LIMIT * e[0]  # the first stage alone keeps it
    assert e[3] <= e[2] and e[4] <= rule.SHRINK * e[2] and 2 * e[4] - e[3] <= rule.LIMIT * e[0]
    monkeypatch.setattr(rule, "MAX_FURTHER", 0)  # without the second stage (and no ISM reference
    monkeypatch.setattr(rule, "sliding_law", lambda model: None)  # to fall back on): a violation
    again = falsify("omr", replay="0:1312", setting=params, reference_share=0)
    assert again["violations"]["level"] == 1 and again["engine"]["dismissed"]["runs"] == []


def test_the_held_input_reference_agrees_and_finds_a_held_law_exit():
    case = get_case("et-example")
    setting = case.parse(dict(ET_CERTIFIED, t_final=2.0))
    report = falsify(case, runs=4, setting=setting, held_share=0.5)
    ivp = report["ivp"]
    assert ivp["runs"] == 2 and ivp["undecided"] == 0 and sum(ivp["violations"].values()) == 0
    assert all(r["level_engine"] == pytest.approx(r["level"], abs=1e-3) for r in ivp["compared"])
    setting = case.parse({"t_final": 4.0})
    design = case.design(setting)
    model = case.falsify_model(setting, design)
    slow = dict(setting, h_min=0.6, h_max=0.7)  # rule (73) held beyond Lemma 8 (see test_runner)
    held = dataclasses.replace(model, law=lambda step: case.controller(design, slow, "event"))
    sc = draw(held, 0, np.arange(12))
    exits = np.flatnonzero(integrate(held, sc).level > 1.01)[:2]  # the engine's exits, found again
    out = held_report(held, sc, exits, {})
    assert exits.size == 2 and out["violations"]["level"] == 2 and out["undecided"] == 0
    assert all(r["gap"] is None or r["gap"] >= 0.6 - 1e-9 for r in out["compared"])
