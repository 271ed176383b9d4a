"""The ip-example panel in stages: the previous design's run, its re-check, then the solve."""

import re

import numpy as np

from ccbook import get_case
from ccbook.cases import explore_case
from ccbook.cases.ip_example._recheck import recheck, recheck_stages
from ccbook.methods.interval._certificate import invariance_checks
from ccbook.methods.interval._safe_set import interval_faces

SHORT = {"t_final": 1.0}


def _text(status: str) -> str:
    """The status line without its timing and tags."""
    return re.sub(r"<[^>]+>", "", re.sub(r" <span style='color:#777'>\(.*?\)</span>", "", status))


def _recorder(panel):
    """Every status line the panel writes, with the state and the result drawn when it was written."""
    seen = []

    def note(change):
        result = panel.result
        seen.append(
            {
                "state": panel.state,
                "text": _text(change["new"]),
                "setting": None if result is None else dict(result["setting"]),
                "first": result is not None and "designed_at" in result,
                "holds": result is not None and all(c.passed for c in result["design"].checks.values()),
            }
        )

    panel.status.observe(note, "value")
    return seen


def test_recheck_is_the_certificate_at_the_new_setting():
    case = get_case("ip-example")
    old = case.parse(SHORT)
    design = case.design(old)
    for change, verdict in (({"u_max": 3.0}, "certified"), ({"h": 0.25}, "certifying")):
        new = case.parse(dict(SHORT, **change))
        result = recheck(case, design, old, new)
        assert result["state"] == verdict and result["setting"] == new and result["designed_at"] == old
        record = result["design"]
        assert not record.margins and not record.certified  # no LMI was solved at the new setting
        np.testing.assert_array_equal(record.matrices["X1"], design.matrices["X1"])
        # the checks are those of the new predictor, computed here anew
        faces = interval_faces(case.polytope(new))
        again, _ = invariance_checks(case.sampled(new), design.matrices, faces=faces, level=1.0)
        for name, check in again.items():
            assert record.checks[name].passed == check.passed and record.checks[name].value == check.value
        assert {"handover_reached", "mpc_phase_in_constraints"} <= set(record.checks)
        assert (verdict == "certified") == all(c.passed for c in record.checks.values())


def test_a_move_draws_the_recheck_first_and_the_solved_design_last():
    panel = explore_case("ip-example", **SHORT)
    seen = _recorder(panel)
    for change, first_state in (("u_max", "certified"), ("h", "certifying")):
        seen.clear()
        value = 3.0 if change == "u_max" else 0.25
        panel.controls[change].value = value
        assert [s["first"] for s in seen] == [True, True, False]
        run, first, last = seen
        # the run is drawn before any check: never "Certified", the record has no check yet
        assert run["state"] == "certifying" and run["text"].startswith("Certifying…")
        assert "Certified" not in run["text"] and "being re-checked" in run["text"]
        assert run["setting"][change] == value
        assert first["state"] == first_state and first["setting"][change] == value
        assert ("Certified" in first["text"]) == first["holds"] == (first_state == "certified")
        assert "previous" in first["text"] and "being solved" in first["text"]
        if first_state == "certifying":
            assert first["text"].startswith("Certifying…") and "Certified" not in first["text"]
        fresh = explore_case("ip-example", **dict(SHORT, u_max=3.0, h=panel.values()["h"]))
        assert last["setting"][change] == value and last["text"] == _text(fresh.status.value)
        assert panel.state == fresh.state == "certified" and "designed_at" not in panel.result


def test_an_infeasible_setting_after_the_first_stage_keeps_the_last_solved_drawing():
    panel = explore_case("ip-example", w_lo=-0.5, **SHORT)
    good = panel.result
    ellipse = np.array(panel.artists["ell"].get_xydata())
    seen = _recorder(panel)
    panel.controls["w_hi"].value = 0.5  # the program has no design there: stage 2 is infeasible
    assert seen[0]["first"]  # the first stage was drawn
    assert panel.state == "infeasible" and "Infeasible" in seen[-1]["text"]
    assert all(s["state"] != "certified" or s["holds"] for s in seen)
    assert panel.result is good
    np.testing.assert_array_equal(panel.artists["ell"].get_xydata(), ellipse)


def test_a_move_during_the_solve_makes_its_result_stale():
    """The second stage of a superseded setting is never drawn; the final drawing is the latest setting's."""
    panel = explore_case("ip-example", coalesce=True, **SHORT)
    staged = panel.case.explore_stages

    def interrupted(values, previous):
        first, rest = staged(values, previous)

        def late():
            result = rest()
            if values["u_max"] == 3.0:
                panel.controls["u_max"].value = 2.5  # the reader moves on while 3.0 is being solved
            return result

        return first, late

    panel.case.explore_stages = interrupted
    seen = _recorder(panel)
    panel.controls["u_max"].value = 3.0
    assert panel.wait(300.0)
    finals = [s for s in seen if not s["first"]]
    assert [s["setting"]["u_max"] for s in finals] == [2.5]  # 3.0's solved design was never drawn
    assert panel.result["setting"]["u_max"] == 2.5 and "designed_at" not in panel.result
    assert all(s["state"] != "certified" or s["holds"] for s in seen)
    fresh = explore_case("ip-example", **dict(SHORT, u_max=2.5))
    assert _text(panel.status.value) == _text(fresh.status.value)


def test_compute_replays_the_handover_inputs_and_draws_what_a_fresh_run_gives():
    """The panel's run uses the hand-over check's law (its MPC inputs); a fresh law gives the same run."""
    case = get_case("ip-example")
    setting = case.parse(SHORT)
    result = case.compute(setting)
    traj, log = case.logged_run(result["design"], setting, "switched")
    np.testing.assert_array_equal(result["traj"].x, traj.x)
    np.testing.assert_array_equal(result["traj"].u, traj.u)
    assert result["log"]["mode"] == log["mode"] and np.array_equal(result["log"]["u"], log["u"])


def test_the_run_is_drawn_first_and_the_recheck_replays_its_inputs():
    """Stage one draws the old design's run unchecked; stage two judges it, with the same run."""
    case = get_case("ip-example")
    old = case.parse(SHORT)
    design = case.design(old)
    new = case.parse(dict(SHORT, u_max=3.0))
    run, checked = list(recheck_stages(case, design, old, new))
    assert run["state"] == "certifying" and not run["design"].checks and run["designed_at"] == old
    assert checked["traj"] is run["traj"] and checked["design"].checks
    # the drawn run is what a fresh law of the old design gives at the new setting
    traj, log = case.logged_run(design, new, "switched")
    np.testing.assert_array_equal(run["traj"].x, traj.x)
    np.testing.assert_array_equal(run["traj"].u, traj.u)
    assert run["log"]["mode"] == log["mode"]
    again = recheck(case, design, old, new)
    assert again["state"] == checked["state"]
    assert {k: (c.passed, c.value) for k, c in again["design"].checks.items()} == {
        k: (c.passed, c.value) for k, c in checked["design"].checks.items()
    }


def test_a_move_after_the_drawn_run_skips_the_recheck():
    """A move that comes as the run is drawn supersedes the setting: its re-check is never computed."""
    panel = explore_case("ip-example", coalesce=True, **SHORT)
    staged = panel.case.explore_stages
    computed = []

    def interrupted(values, previous):
        first, rest = staged(values, previous)
        if first is None:
            return first, rest

        def stages():
            for k, result in enumerate(first):
                computed.append((values["u_max"], k))
                if values["u_max"] == 3.0:
                    panel.controls["u_max"].value = 2.5  # the reader moves on as the run is drawn
                yield result

        return stages(), rest

    panel.case.explore_stages = interrupted
    seen = _recorder(panel)
    panel.controls["u_max"].value = 3.0
    assert panel.wait(300.0)
    assert (3.0, 0) in computed and (3.0, 1) not in computed
    assert [s["setting"]["u_max"] for s in seen if s["first"]][0] == 3.0
    assert [s["setting"]["u_max"] for s in seen if not s["first"]] == [2.5]
    assert all(s["state"] != "certified" or s["holds"] for s in seen)
