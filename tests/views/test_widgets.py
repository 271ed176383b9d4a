"""The Explore panel: built headless, infeasible settings keep the last good drawing, moves coalesce."""

import re
import time

import numpy as np

from ccbook.cases import explore_case


def test_panel_runs_once_with_defaults_and_reports_feasible():
    panel = explore_case("saturation-demo")
    assert panel.error is None and panel.result is not None
    assert panel.state == "certified" and "Certified" in panel.status.value and "ms" in panel.status.value
    assert set(panel.controls) == {"u_max"}
    assert panel.controls["u_max"].widget.continuous_update is False


def test_infeasible_setting_keeps_the_last_good_drawing():
    panel = explore_case("saturation-demo")
    good = panel.result
    ellipse = np.array(panel.artists["ellipse"].get_xydata())
    panel.controls["u_max"].value = 0.3  # triggers the observer: infeasible
    assert panel.error is not None and "Infeasible" in panel.status.value
    assert "u_max" in panel.status.value
    assert panel.result is good
    np.testing.assert_array_equal(panel.artists["ellipse"].get_xydata(), ellipse)
    panel.controls["u_max"].value = 2.0  # feasible again: redrawn
    assert panel.error is None and panel.result is not good
    assert not np.allclose(panel.artists["ellipse"].get_xydata(), ellipse)


def test_panel_compute_is_pure_and_matches_the_case():
    panel = explore_case("saturation-demo", u_max=1.5)
    again = panel.case.explore_compute(panel.case.parse({"u_max": 1.5}))
    np.testing.assert_allclose(again["design"].matrices["R"], panel.result["design"].matrices["R"], rtol=1e-6)


def _status_text(panel) -> str:
    """The status line without its timing (which differs between two solves of one setting)."""
    return re.sub(r" <span style='color:#777'>\(.*?\)</span>", "", panel.status.value)


def test_moves_faster_than_the_panel_answers_are_coalesced():
    """20 moves within a second: the latest setting is solved and drawn, not a queue of stale ones."""
    panel = explore_case("pendulum", coalesce=True)
    assert panel.solves == 1
    values = [round(5.0 + 0.1 * k, 2) for k in range(20)]
    start = time.monotonic()
    for value in values:
        panel.controls["u_max"].value = value
    assert time.monotonic() - start < 1.0  # the 20 moves came within one second
    assert panel.wait(120.0)
    assert 1 < panel.solves < 1 + len(values)  # the latest was solved; not every move
    assert panel.result["setting"]["u_max"] == values[-1] and panel.error is None
    fresh = explore_case("pendulum", coalesce=False, u_max=values[-1])
    assert _status_text(panel) == _status_text(fresh)
    for mine, theirs in zip(panel.fig.axes, fresh.fig.axes, strict=True):  # the picture of the last setting
        for a, b in zip(mine.get_lines(), theirs.get_lines(), strict=True):
            np.testing.assert_allclose(a.get_xydata(), b.get_xydata(), rtol=1e-5, atol=1e-8)


def test_outside_a_kernel_a_move_is_solved_at_once():
    panel = explore_case("saturation-demo")
    assert not panel.coalesce
    panel.controls["u_max"].value = 1.5
    assert panel.solves == 2 and panel.result["setting"]["u_max"] == 1.5 and panel.wait(0.0)
