"""The Explore panel's controls: one widget per parameter, which of them matter, and computed hints.

A float slider has no readout of its own: ipywidgets writes negative readouts with the Unicode minus
and ignores "−0.150" typed back into them. A linked number box beside the slider shows the value with an
ASCII minus and takes typed values.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import ipywidgets as widgets

from ccbook.errors import CcbookError
from ccbook.views._status import number

__all__ = ["Control", "make_control", "neighbours", "find_hint"]


class Control:
    """The widget of one parameter: ``value`` reads it, ``box`` is what the panel lays out.

    Attributes
    ----------
    param : ccbook.cases.Param
    widget : ipywidgets.ValueWidget
        The slider (or toggle buttons) whose ``value`` the panel observes.
    text : ipywidgets.BoundedFloatText or None
        The number box of a float slider (linked both ways).
    box : ipywidgets.Widget
    """

    def __init__(self, param, value: Any):
        self.param = param
        self.text = None
        self.doc = param.doc
        common = {"description": param.name, "tooltip": param.doc, "style": {"description_width": "initial"}}
        if param.choices is not None:
            self.widget = widgets.ToggleButtons(options=list(param.choices), value=value, **common)
            self.widget.style.button_width = "auto"
            self.box = self.widget
            return
        lo, hi, step = param.slider
        if param.kind == "int":
            self.widget = widgets.IntSlider(
                min=int(lo), max=int(hi), step=int(step), value=int(value), continuous_update=False, **common
            )
            self.box = self.widget
            return
        self.widget = widgets.FloatSlider(
            min=lo, max=hi, step=step, value=float(value), continuous_update=False, readout=False, **common
        )
        self.widget.layout.width = "15em"
        self.text = widgets.BoundedFloatText(
            min=lo, max=hi, step=step, value=float(value), layout=widgets.Layout(width="6em")
        )
        widgets.link((self.widget, "value"), (self.text, "value"))
        self.box = widgets.HBox([self.widget, self.text])

    @property
    def value(self):
        """The current value."""
        return self.widget.value

    @value.setter
    def value(self, new) -> None:
        self.widget.value = new

    @property
    def disabled(self) -> bool:
        """Whether the control is greyed out (the parameter changes nothing in this mode)."""
        return self.widget.disabled

    def sync(self, values: Mapping[str, Any]) -> None:
        """Disable the control where its parameter changes nothing, saying when it matters."""
        active = self.param.is_active(values)
        for w in (self.widget, self.text):
            if w is not None:
                w.disabled = not active
        self.widget.tooltip = self.doc if active else f"{self.doc} ({self.param.when_active()})"

    def observe(self, handler) -> None:
        """Call ``handler(change)`` when the value changes."""
        self.widget.observe(handler, names="value")


def make_control(param, value: Any) -> Control:
    """The control of a parameter that declares a slider or a toggle."""
    return Control(param, value)


def neighbours(
    controls: Sequence[Control],
    values: Mapping[str, Any],
    toggles: Sequence[str] = (),
    skip: Sequence[str] = (),
):
    """Settings one slider step (or one other choice of a listed toggle) away, as (key, value) pairs.

    The toggles' other choices come first; then each active slider not in ``skip`` one step down and up (a
    slider at its minimum (maximum) has no lower (upper) neighbour).
    """
    out = [
        (c.param.name, v)
        for c in controls
        if c.param.name in toggles and c.param.is_active(values)
        for v in c.param.choices
        if v != values[c.param.name]
    ]
    for c in controls:
        p = c.param
        if p.choices is not None or p.name in skip or not p.is_active(values):
            continue
        lo, hi, step = p.slider
        v = values[p.name]
        for new in (v - step, v + step):
            if lo - 1e-12 <= new <= hi + 1e-12:
                out.append((p.name, int(round(new)) if p.kind == "int" else round(float(new), 12)))
    return out


def find_hint(
    case, values: Mapping[str, Any], controls: Sequence[Control], limit: int = 24, budget_s: float = 2.0
) -> str:
    """A neighbouring setting that has a design (certified ones first), in words; "" if none is found.

    At most ``limit`` designs are tried (bounded before work starts), and none is started after
    ``budget_s`` seconds. Parameters in ``case.design_free`` change no design and are not tried.
    """
    if limit < 0 or budget_s < 0:
        raise ValueError(f"limit and budget_s must be ≥ 0, got {limit}, {budget_s}")
    found, start = None, time.perf_counter()
    toggles, skip = getattr(case, "hint_toggles", ()), getattr(case, "design_free", ())
    for key, new in neighbours(controls, values, toggles, skip)[:limit]:
        if time.perf_counter() - start > budget_s:
            break
        try:
            design = case.design(case.parse(dict(values, **{key: new})))
        except CcbookError:
            continue
        if design.certified:
            return f"Hint: {key} = {number(new)} has a certified design."
        found = found or (key, new)
    if found:
        return f"Hint: {found[0]} = {number(found[1])} has a design (not certified)."
    return ""
