"""The Explore panel: built headless, infeasible settings keep the last good drawing."""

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
