"""The panel's staged updates (``explore_stages``): results drawn in turn, the last good drawing kept."""

import numpy as np

from ccbook.cases import explore_case
from ccbook.errors import InfeasibleDesign


def _staged(panel, stages):
    """Give the panel's case an ``explore_stages`` whose first stages are ``stages(values)`` (a generator)."""
    case = panel.case
    calls = []

    def explore_stages(values, previous):
        calls.append(previous)
        return stages(values), lambda: case.explore_compute(values)

    case.explore_stages = explore_stages
    return calls


def _states(panel):
    seen = []
    panel.status.observe(lambda change: seen.append((panel.state, change["new"])), "value")
    return seen


def test_each_first_stage_is_drawn_in_turn_then_the_final_one():
    panel = explore_case("pendulum", t_final=2.0)
    order = []

    def stages(values):
        result = panel.case.explore_compute(values)  # computed at this setting: its verdict holds here
        order.append("first computed")
        yield {**result, "state": "certifying"}
        order.append("second computed")  # only after the first stage was drawn
        yield {**result, "state": "certified" if result["design"].certified else "certifying"}

    calls = _staged(panel, stages)
    seen = _states(panel)
    panel.status.observe(lambda change: order.append(f"drawn {panel.state}"), "value")
    panel.controls["u_max"].value = panel.controls["u_max"].value * 0.9
    verdict = "certified" if panel.result["design"].certified else "certifying"
    assert verdict == "certified"  # the setting has a certified design: the second stage says so
    assert order[:4] == ["first computed", "drawn certifying", "second computed", f"drawn {verdict}"]
    assert [s for s, _ in seen] == ["certifying", verdict, panel.state]
    assert calls[-1] is not None  # the last finished result is handed on as ``previous``


def test_a_failing_stage_after_a_drawn_one_keeps_the_last_good_drawing():
    panel = explore_case("pendulum", t_final=2.0)
    good = panel.result
    before = [np.array(line.get_xydata()) for ax in panel.fig.axes for line in ax.get_lines()]

    def stages(values):
        result = panel.case.explore_compute(values)
        yield {**result, "state": "certifying"}
        raise InfeasibleDesign("pendulum", "no design in the second stage")

    _staged(panel, stages)
    seen = _states(panel)
    panel.controls["u_max"].value = panel.controls["u_max"].value * 0.9
    assert seen[0][0] == "certifying" and panel.state == "infeasible"
    assert panel.result is good
    after = [np.array(line.get_xydata()) for ax in panel.fig.axes for line in ax.get_lines()]
    assert len(after) == len(before) and all(
        np.array_equal(a, b, equal_nan=True) for a, b in zip(after, before)
    )
