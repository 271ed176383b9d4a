"""The Explore panel: sliders → re-solve → redraw in place, with a status line.

The panel pattern (README, "Architecture"), the same for every case:

- one slider per case parameter that declares a slider range (toggle buttons for choices), all with
  ``continuous_update=False`` so a drag triggers one solve, not fifty;
- a pure compute step, ``case.explore_compute(params)``, that tests call without any widget;
- an in-place render, ``case.explore_render(artists, result)``, that moves existing artists
  (``set_data``) and lets the canvas ``draw_idle``;
- a status line: feasible with the solve time in ms, or the ccbook error that says why not, in
  which case the drawing keeps the last good design.

With ``%matplotlib widget`` (ipympl) the figure is a live canvas updated in place; with any other
backend the panel falls back to re-displaying a PNG of the same figure in an Output widget.
"""

from __future__ import annotations

import html
import io
import time
from typing import Any

import ipywidgets as widgets
import matplotlib as mpl

from ccbook.errors import CcbookError
from ccbook.views.plotting import agg_figure

__all__ = ["ExplorePanel", "explore"]

_OK = "#2ca02c"
_BAD = "#d62728"


def _control(param, value: Any):
    common = {
        "description": param.name,
        "continuous_update": False,
        "tooltip": param.doc,
        "style": {"description_width": "initial"},
    }
    if param.choices is not None:
        common.pop("continuous_update")
        return widgets.ToggleButtons(options=list(param.choices), value=value, **common)
    lo, hi, step = param.slider
    if param.kind == "int":
        return widgets.IntSlider(min=int(lo), max=int(hi), step=int(step), value=int(value), **common)
    return widgets.FloatSlider(min=lo, max=hi, step=step, value=float(value), readout_format=".3g", **common)


def _interactive_backend() -> bool:
    backend = mpl.get_backend().lower()
    return "ipympl" in backend or backend == "widget"


#: the status line's heading for each error kind: a value that is not admissible is not "infeasible"
_ERROR_TITLES = {"bad_input": "Invalid input", "infeasible": "Infeasible"}


class ExplorePanel:
    """An Explore panel for one case.

    Parameters
    ----------
    case : ccbook.cases.Case
        The case whose parameters become sliders (the panel reads it, it never imports ``cases``).
    figsize : (float, float)
    **overrides
        Starting values of any case parameter (sliders included).

    Attributes
    ----------
    controls : dict of str → widget
    status : ipywidgets.HTML
    fig : matplotlib Figure
    result : object
        What ``explore_compute`` returned for the last feasible setting (the one drawn).
    error : CcbookError or None
        Why the current setting has no design, if it has none.
    widget : ipywidgets.VBox
    """

    def __init__(self, case, figsize=(10.0, 4.0), **overrides):
        self.case = case
        self.params = self.case.parse(overrides)
        self.controls = {p.name: _control(p, self.params[p.name]) for p in self.case.slider_params()}
        self.status = widgets.HTML()
        self.summary = widgets.HTML()
        self.interactive = _interactive_backend()
        self.fig = self._figure(figsize)
        self.artists = self.case.explore_figure(self.fig, self.params)
        self.output = None if self.interactive else widgets.Output()
        self.result = None
        self.error: CcbookError | None = None
        for control in self.controls.values():
            control.observe(self._changed, names="value")
        self.update()
        view = self.fig.canvas if self.interactive else self.output
        self.widget = widgets.VBox(
            [
                widgets.HBox(list(self.controls.values()), layout=widgets.Layout(flex_flow="row wrap")),
                self.status,
                view,
            ]
        )

    def _figure(self, figsize):
        if self.interactive:
            import matplotlib.pyplot as plt

            with plt.ioff():
                fig = plt.figure(figsize=figsize)
            fig.canvas.header_visible = False
            return fig
        return agg_figure(figsize=figsize)

    def values(self) -> dict[str, Any]:
        """The current parameter values: fixed ones and the sliders'."""
        current = dict(self.params)
        current.update({name: control.value for name, control in self.controls.items()})
        return current

    def _changed(self, change) -> None:
        self.update()

    def update(self) -> bool:
        """Re-solve and redraw for the current values; returns whether the setting was feasible."""
        start = time.perf_counter()
        try:
            params = self.case.parse(self.values())
            self.summary.value = self.case.explore_summary(params)
            result = self.case.explore_compute(params)
        except CcbookError as exc:
            self.error = exc
            kept = " The drawing shows the last feasible setting." if self.result is not None else ""
            title = _ERROR_TITLES.get(exc.kind, "Error")
            self.status.value = f"<b style='color:{_BAD}'>{title}:</b> {html.escape(str(exc))}.{kept}"
            return False
        text = self.case.explore_render(self.artists, result)
        self.result, self.error = result, None
        self._redraw()
        solve_ms = 1e3 * result["design"].solve_time
        total_ms = 1e3 * (time.perf_counter() - start)
        self.status.value = (
            f"<b style='color:{_OK}'>Feasible</b> — solve {solve_ms:.1f} ms, "
            f"whole update {total_ms:.0f} ms. {html.escape(text)}"
        )
        return True

    def _redraw(self) -> None:
        if self.interactive:
            self.fig.canvas.draw_idle()
            return
        from IPython.display import Image, display

        buf = io.BytesIO()
        self.fig.savefig(buf, format="png")
        with self.output:
            self.output.clear_output(wait=True)
            display(Image(data=buf.getvalue()))

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)


def explore(case, **overrides) -> ExplorePanel:
    """The Explore panel of a case object (``ccbook.explore_case`` takes a case name too)."""
    return ExplorePanel(case, **overrides)
