"""Explore panels of every case: 840 px wide, no overlapping text, status states, modes, hints, map."""

import itertools

import numpy as np
import pytest

from ccbook.cases import CASES, Param, explore_case, get_case
from ccbook.errors import InfeasibleDesign
from ccbook.views._canvas import panel_figure
from ccbook.views._controls import Control, find_hint, neighbours
from ccbook.views._feasibility import CERTIFIED, INFEASIBLE, feasibility_grid
from ccbook.views._status import LINE_HEIGHT, STATES, number, setting_text, status_html


def _shown(labels, limits, coord):
    lo, hi = sorted(limits)
    tol = 1e-9 * max(1.0, hi - lo)
    return [t for t in labels if lo - tol <= t.get_position()[coord] <= hi + tol]


def _texts(ax):
    """Tick labels drawn (inside the view limits), axis labels and the title of one axes."""
    items = [
        *_shown(ax.get_xticklabels(), ax.get_xlim(), 0),
        *_shown(ax.get_yticklabels(), ax.get_ylim(), 1),
        ax.xaxis.label,
        ax.yaxis.label,
        ax.title,
    ]
    return [t for t in items if t.get_visible() and t.get_text().strip()]


def _overlap(a, b) -> bool:
    return a.x0 < b.x1 - 0.5 and b.x0 < a.x1 - 0.5 and a.y0 < b.y1 - 0.5 and b.y0 < a.y1 - 0.5


@pytest.fixture(scope="module", params=sorted(CASES))
def drawn(request):
    """Each case's panel figure, drawn at its defaults on an Agg canvas."""
    case = get_case(request.param)
    params = case.parse({"t_final": 3.0} if any(p.name == "t_final" for p in case.params) else {})
    fig = panel_figure(case.explore_figsize)
    artists = case.explore_figure(fig, params)
    case.explore_render(artists, case.explore_compute(params))
    fig.canvas.draw()
    return request.param, fig


def test_panel_figure_fits_840_px(drawn):
    name, fig = drawn
    width, _ = fig.canvas.get_width_height()
    assert width <= 840, name
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:  # nothing is drawn outside the figure on the right
        assert ax.get_tightbbox(renderer).x1 <= width + 1, (name, ax.get_title())


def test_text_of_different_axes_does_not_overlap(drawn):
    name, fig = drawn
    renderer = fig.canvas.get_renderer()
    boxes = [[t.get_window_extent(renderer) for t in _texts(ax)] for ax in fig.axes]
    for (i, a), (j, b) in itertools.combinations(enumerate(boxes), 2):
        for ba, bb in itertools.product(a, b):
            assert not _overlap(ba, bb), (name, i, j, ba, bb)


def test_every_axis_of_a_panel_is_labelled(drawn):
    name, fig = drawn
    for ax in fig.axes:  # an axes whose x tick labels are hidden shares the x label of the one below
        shows_x = any(t.get_visible() for t in ax.get_xticklabels())
        assert ax.get_ylabel() and (ax.get_xlabel() or not shows_x), (name, ax.get_title())


def test_panel_figure_refuses_a_wider_figure():
    from ccbook.errors import InvalidInput

    with pytest.raises(InvalidInput, match="840 px"):
        panel_figure((10.0, 4.0))


# The status line.
def test_numbers_are_written_as_numbers():
    assert number(np.array([2.0])) == "2"
    assert number(np.float64(0.17340000001)) == "0.1734"
    assert number(-0.15) == "-0.15" and "\u2212" not in number(-0.15)
    assert number(-0.0) == "0"
    assert number((0.5, -1.25)) == "(0.5, -1.25)"
    assert number(3) == "3" and number("valid") == "valid" and number(True) == "true"
    assert setting_text({"u_max": np.array([2.0]), "w_bar": 4.0}) == "u_max = 2, w_bar = 4"


def test_status_has_five_states_in_five_colours():
    colours = {STATES[s][1] for s in STATES}
    assert len(colours) == len(STATES) == 5 and "certifying" in STATES
    html = status_html("not certified", detail="K = (1, 2)", failures=["Lemma 8 (72)"], timing="2 ms")
    assert "Solved, not certified (fails Lemma 8 (72))" in html and STATES["not certified"][1] in html
    assert "2 ms" in html and "K = (1, 2)" in html
    html = status_html("infeasible", "u_max = 2", "Lemma 7: x < y", hint="Hint: u_max = 2.1 has a design.")
    colour = STATES["infeasible"][1]
    assert html.startswith(f"<div style='line-height:{LINE_HEIGHT}'><b style='color:{colour}'>")
    assert html.endswith("</div>") and "Infeasible</b>" in html
    assert "at u_max = 2" in html and "x &lt; y" in html and "last feasible" in html and "<i>Hint" in html
    assert "Invalid input" in status_html("invalid", "r = 0.6", "r: must lie inside")
    assert "Certified" in status_html("certified") and "not" not in status_html("certified")
    with pytest.raises(ValueError, match="state"):
        status_html("feasible")


def test_panel_status_uses_the_sliders_names_and_values():
    panel = explore_case("pendulum", t_final=2.0)
    assert panel.state == "certified" and "Certified" in panel.status.value
    assert panel.status.layout.height  # a fixed height: the figure does not jump
    panel.controls["u_max"].value = 2.0
    assert panel.state == "infeasible"
    text = panel.status.value
    assert "u_max = 2," in text and "w_bar = 4," in text and "delta_p = 0.1734" in text
    assert "[" not in text and "delta_bar" not in text and "u_max=" not in text
    assert "tau" not in text  # τ changes nothing with the discontinuous ISM


def test_invalid_input_is_its_own_state():
    panel = explore_case("pendulum", t_final=2.0)
    good = panel.result
    panel.controls["r"].value = 0.6  # |r| must stay inside |x1| < 0.698: admissible; now shrink x_bar
    panel.fixed["x_bar"] = (0.5, 0.9, 2.5)
    panel.update()
    assert panel.state == "invalid" and "Invalid input" in panel.status.value and panel.result is good


def test_ascii_readouts_linked_to_the_slider():
    panel = explore_case("ip-example", t_final=1.0)
    control = panel.controls["w_lo"]
    assert control.widget.readout is False and control.text is not None
    control.text.value = -0.1
    assert control.value == pytest.approx(-0.1)
    control.value = -0.12
    assert control.text.value == pytest.approx(-0.12)


# Sliders that change nothing in a mode.
@pytest.mark.parametrize(
    ("case", "key", "mode", "off", "on"),
    [
        ("pendulum", "tau", "controller", "ism", "ism-continuous"),
        ("ip-example", "gamma", "form", "valid", "thesis"),
        ("ip-example", "alpha", "form", "valid", "dissipation"),
        ("et-example", "shift", "form", "valid", "thesis"),
    ],
)
def test_inactive_sliders_are_disabled_with_a_tooltip(case, key, mode, off, on):
    c = get_case(case)
    param = c.param(key)
    control = Control(param, param.default)
    values = c.defaults()
    control.sync(dict(values, **{mode: off}))
    assert control.disabled and f"{mode} = {on}" in control.widget.tooltip
    control.sync(dict(values, **{mode: on}))
    assert not control.disabled and control.widget.tooltip == param.doc


def test_inactive_parameters_really_change_nothing_there():
    c = get_case("et-example")
    base = c.parse({})
    a, b = c.design(base), c.design(dict(base, shift=0.5))
    np.testing.assert_array_equal(a.matrices["K"], b.matrices["K"])
    ip = get_case("ip-example")
    p = ip.parse({"t_final": 1.0})
    a, b = ip.design(p), ip.design(dict(p, gamma=20.0))
    np.testing.assert_array_equal(a.matrices["R"], b.matrices["R"])


def test_kappa1_and_gamma2_show_their_effect_in_the_status():
    panel = explore_case("et-example", t_final=2.0)
    before = panel.status.value
    assert "(72) margin t =" in before and "(77)" in before
    panel.controls["kappa1"].value = 0.5
    assert panel.status.value != before and panel.state == "not certified"
    assert "Lemma 8 (72)" in panel.status.value


# Hints.
def test_neighbours_stay_inside_the_slider_range():
    p = Param("k", 0.05, "a gain", low=0.0, slider=(0.05, 1.0, 0.05))
    c = Control(p, 0.05)
    assert neighbours([c], {"k": 0.05}) == [("k", 0.1)]
    assert neighbours([c], {"k": 1.0}) == [("k", 0.95)]
    assert neighbours([c], {"k": 0.5}, skip=["k"]) == []
    t = Control(Param("mode", "a", "a mode", choices=("a", "b"), toggle=True), "a")
    assert neighbours([c, t], {"k": 0.5, "mode": "a"}, toggles=["mode"])[0] == ("mode", "b")


def test_hints_are_computed_never_beyond_a_slider_end():
    case = get_case("et-example")
    controls = [Control(p, p.default) for p in case.slider_params()]
    values = dict(case.parse({}), kappa2=0.05)  # at the slider's minimum: Lemma 9 fails
    with pytest.raises(InfeasibleDesign):
        case.design(case.parse(values))
    hint = find_hint(case, values, controls, budget_s=120.0)  # a wall-clock budget: none under test
    key, value = hint.split(": ", 1)[1].split(" has")[0].split(" = ")
    assert key != "kappa2" or float(value) > 0.05
    assert case.design(case.parse(dict(values, **{key: float(value)}))) is not None
    assert "lower kappa2" not in hint and "raise gamma3" not in hint


def test_ip_example_hint_names_the_panels_own_toggle():
    panel = explore_case("ip-example", t_final=1.0, form="dissipation")
    panel.controls["h"].value = 0.1  # the fixed (alpha, r0_bound) of Lemma 6 has no design at h = 0.1
    assert panel.state == "infeasible"
    assert "IntervalFeedbackProblem" not in panel.status.value
    assert "Hint: tuning = grid has a" in panel.status.value  # the panel's toggle, tried first


# The feasibility map.
def test_feasibility_grid_is_one_small_function_of_case_and_two_ranges():
    case = get_case("pendulum")
    params = case.parse({})
    seen = []
    grid = feasibility_grid(
        case, params, "u_max", [2.0, 8.0], "w_bar", [1.0, 7.0], progress=lambda d, n: seen.append(d)
    )
    assert grid.shape == (2, 2) and seen == [1, 2, 3, 4]
    assert grid[0, 1] == CERTIFIED and grid[1, 0] == INFEASIBLE


def test_map_is_on_a_button_and_kept_per_setting():
    panel = explore_case("pendulum", t_final=1.0)
    assert "out of date" in panel.map_view.value
    grid = panel.compute_map()
    assert "★" in panel.map_view.value
    panel.controls["u_max"].value = 7.0  # an axis of the map: kept, the star moves
    assert panel.compute_map() is grid and "★" in panel.map_view.value
    panel.controls["alpha"].value = 0.2  # another setting: out of date until the button
    assert "out of date" in panel.map_view.value


# The knife edge of chapter 4's defaults.
@pytest.mark.parametrize("key", ["w_lo", "alpha"])
def test_ip_example_defaults_have_room_one_step_each_way(key):
    case = get_case("ip-example")
    params = case.parse({"t_final": 1.0})
    lo, hi, step = case.param(key).slider
    for value in (params[key] - step, params[key] + step):
        assert lo <= value <= hi
        assert case.design(dict(params, **{key: value})).feasible, (key, value)


def test_the_layout_is_recomputed_only_when_the_text_needs_other_room():
    from ccbook.views._canvas import prepare_draw

    fig = panel_figure()
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1])
    memo = {}
    assert prepare_draw(fig, memo) and fig.get_layout_engine() is not None
    fig.canvas.draw()
    box = ax.get_position().bounds
    assert not prepare_draw(fig, memo)  # nothing changed: the axes keep their place
    fig.canvas.draw()
    assert ax.get_position().bounds == box
    ax.set_ylim(-100.0, 100.0)  # wider tick labels
    assert prepare_draw(fig, memo)
