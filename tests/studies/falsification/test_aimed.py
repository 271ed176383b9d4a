"""The aimed starts: boundary points and disturbance corners where the applied law pushes outwards fastest.

Issue 18 §1b: the boundary-layer law (116) of umr-lemniscate leaves ℰ(R) from such starts (as
``tests/cases/umr/test_applied_law.py`` shows with its own equations); random boundary starts miss them.
"""

import dataclasses

import numpy as np
import pytest

from ccbook import falsify
from ccbook.cases import get_case
from ccbook.errors import InvalidInput
from ccbook.studies.falsification._scenarios import (
    AIM_TOP,
    DIST_KINDS,
    MAX_AIM,
    START_KINDS,
    aim,
    draw,
    referenced,
)

SHORT = {"t_final": 3.0}


def _model(name, params):
    case = get_case(name)
    p = case.parse(params)
    return case.falsify_model(p, case.design(p))


def test_aimed_candidates_lie_on_the_boundary_at_their_instant_and_are_ranked_outward_first():
    model = _model("umr-lemniscate", {"controller": "ism-continuous", **SHORT})
    top, rate = aim(model, 0)
    assert top.index.size == AIM_TOP and np.all(np.diff(rate) <= 0) and rate[0] > 1.0
    assert np.all(top.start == START_KINDS.index("aimed")) and np.all(top.dist == DIST_KINDS.index("corner"))
    assert np.all(np.abs(top.sign0) == 1.0) and top.t0.max() > 0.0
    for x, t in zip(top.X0[:5], top.t0[:5]):
        assert model.observe(x[None], t)[0, 0] == pytest.approx(1.0, abs=1e-9)
    again, _ = aim(model, 0)
    assert np.array_equal(again.X0, top.X0) and not np.array_equal(aim(model, 1)[0].X0, top.X0)


def test_aimed_runs_replace_the_boundary_runs_with_a_constant_disturbance_only():
    model = _model("pendulum", {})
    sc = draw(model, 0, np.arange(30))
    aimed = np.flatnonzero(sc.start == START_KINDS.index("aimed"))
    assert aimed.tolist() == [1, 4, 16, 19]
    assert np.all(sc.dist[aimed] == DIST_KINDS.index("corner")) and np.all(sc.t0 == 0.0)
    assert np.allclose(model.level(sc.X0[aimed]), 1.0)
    top, _ = aim(model, 0)
    assert np.array_equal(sc.X0[aimed], top.X0[:4])  # the k-th aimed run at the k-th fastest candidate


def test_the_reference_sees_every_tenth_aimed_run_as_it_sees_every_tenth_run():
    model = _model("pendulum", {})
    indices = np.arange(300)
    sc = draw(model, 0, indices)
    rows = referenced(indices, 10)
    aimed = np.flatnonzero(sc.start == START_KINDS.index("aimed"))
    assert set(range(0, 300, 10)) <= set(rows.tolist())  # the runs it saw before, all of them
    picked = [int(i) for i in rows if i % 10]
    assert picked and set(picked) <= set(aimed.tolist())
    assert picked == aimed[::10].tolist()  # the fastest outward candidate first, every tenth after it
    assert referenced(indices, 0).size == 0 and referenced(np.array([1]), 10).tolist() == [0]


def test_aiming_is_bounded_before_work():
    model = _model("saturation-demo", {})
    wide = dataclasses.replace(model, w_bound=np.ones(12))
    with pytest.raises(InvalidInput, match=str(MAX_AIM)):
        aim(wide, 0)


@pytest.fixture(scope="module")
def boundary_layer():
    return falsify("umr-lemniscate", runs=5, setting={"controller": "ism-continuous", **SHORT})


def test_aimed_starts_find_the_exit_of_the_boundary_layer_law(boundary_layer):
    report = boundary_layer
    assert not report["certified"] and report["failed_hypotheses"] == ["applied_law"]
    assert report["engine"]["violations"]["level"] == 2  # runs 1 and 4, the aimed ones
    worst = report["engine"]["worst"]["level"]
    assert worst["start"] == "aimed" and worst["disturbance"] == "corner" and worst["excess"] > 0.01
    assert report["engine"]["chattering"]["level"] == 0 and report["engine"]["integration"]["level"] == 0


def test_replay_of_an_aimed_run_reproduces_it(boundary_layer):
    worst = boundary_layer["engine"]["worst"]["level"]
    params = {"controller": "ism-continuous", **SHORT}
    again = falsify("umr-lemniscate", setting=params, replay=worst["id"], reference_share=0)
    same = again["engine"]["worst"]["level"]
    assert same["excess"] == worst["excess"] and same["x0"] == worst["x0"] and same["t0"] == worst["t0"]


@pytest.mark.parametrize("name", ["umr-lemniscate", "pendulum"])
def test_aimed_starts_find_no_violation_of_a_certified_design(name):
    report = falsify(name, runs=5, setting=SHORT)
    assert report["certified"] and sum(report["violations"].values()) == 0
