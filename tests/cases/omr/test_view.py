"""The omr Explore panel redraws only what changed and still marks broken faces."""

from dataclasses import replace

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.cases._bench_settings import bench_of
from ccbook.views.plotting import agg_figure


def _marked(line) -> int:
    """How many samples a breach line marks (no breach: a single NaN)."""
    return int(np.isfinite(np.asarray(line.get_xdata(), float)).sum())


@pytest.fixture(scope="module")
def case():
    return get_case("omr")


def test_breaches_are_drawn_when_the_run_leaves_the_workspace(case):
    params = case.parse({"t_final": 2.0})
    fig = agg_figure(figsize=(8.4, 3.6))
    artists = case.explore_figure(fig, params)
    result = case.explore_compute(params)
    text = case.explore_render(artists, result)
    patches = list(artists["box"])
    assert result["design"].certified and "K_xy" in text and _marked(artists["path"]["breach"]) == 0
    outside = dict(result, traj=replace(result["traj"], x=3.0 * result["traj"].x))  # x(0) = 3 > x_max
    text = case.explore_render(artists, outside)
    assert float(text.rsplit("=", 1)[1]) > 1.0
    assert _marked(artists["path"]["breach"]) > 0 and _marked(artists["zx"]["breach"]) > 0
    assert artists["box"] == patches  # the same workspace is not drawn again
    faster = case.parse({"t_final": 2.0, "v_max": 2.7})  # new velocity faces: only the x–ẋ box is new
    case.explore_render(artists, case.explore_compute(faster))
    assert artists["box"][0] is patches[0] and artists["box"][1] is not patches[1]
    assert patches[1].axes is None
    patches = list(artists["box"])
    moved = case.parse({"t_final": 2.0, "x_max": 2.5})
    case.explore_render(artists, case.explore_compute(moved))
    assert artists["box"] != patches and all(p.axes is None for p in patches)  # the old box is removed
    assert _marked(artists["path"]["breach"]) == 0
    assert np.isclose(max(abs(v) for v in artists["box"][0].get_xy()[:, 0]), 2.5)


def test_the_layout_stays_while_the_bench_sliders_move(case):
    from ccbook.views._canvas import panel_figure, prepare_draw

    settings = [case.parse(dict(s, t_final=20.0)) for s in bench_of("omr").settings]
    fig = panel_figure(case.explore_figsize)
    artists = case.explore_figure(fig, settings[0])
    memo, again = {}, []
    for s in settings * 2:
        result = case.explore_compute(s)
        case.explore_render(artists, result)
        again.append(prepare_draw(fig, memo))
        fig.canvas.draw()
        lo, hi = artists["axes"][1].get_ylim()
        assert lo == -hi and hi >= 1.05 * np.max(np.abs(result["errors"]))  # every error is in view
    assert again == [True, False, False, False]
