"""The Explore panel: sliders → re-solve → redraw in place, with a status line.

The panel pattern (README, "Architecture"), the same for every case:

- one slider per case parameter that declares a slider range (toggle buttons for choices), all with
  ``continuous_update=False`` so a drag triggers one solve, not fifty; a slider whose parameter changes
  nothing in the current mode (``Param.active_when``) is disabled, its tooltip says when it matters;
- a pure compute step, ``case.explore_compute(setting)``, that tests call without any widget;
- an in-place render, ``case.explore_render(artists, result)``, that moves existing artists
  (``set_data``); the panel then redraws by blitting (:class:`ccbook.views._blit.Blitter`: the axes'
  frames, ticks and titles are kept as a background, only the data artists are drawn again) and sends
  the picture at once (no ``draw_idle`` round trip through the browser);
- moves faster than the panel answers are coalesced: inside a kernel a change only records that the
  sliders moved, and one worker thread solves and draws the latest setting, then the next latest; a
  burst of moves costs the solve under way and one more, never a queue of stale solves;
- a case whose certificate takes long may compute in stages (``case.explore_stages``: first results
  drawn at once, one after the other, "certifying…" unless one carries a certificate checked at this
  setting, and a continuation for the final one; :meth:`ExplorePanel.update`); a stage of a
  superseded setting is never drawn after a newer move;
- a status line of fixed height, three lines (:func:`ccbook.views._status.status_html`) in one of four states:
  certified, solved but not certified (naming the failed hypotheses), infeasible (the drawing keeps the
  last good design; a hint names a neighbouring setting that has a design, when one is found) and
  invalid input (and "certifying…" between the stages of a two-stage case);
- optionally (``case.explore_map``) a feasibility map over two parameters, on a button, kept per setting;
- each update's timestamps (:attr:`ExplorePanel.trace`: the move's message sent by the browser and
  received, the compute, the status line sent, the picture drawn and sent), which the browser test joins
  with the browser's own times (README, "Live in the browser").

The figure is 8.4 in wide at 100 dpi (840 px) with a constrained layout: a live ipympl canvas updated in
place under ``%matplotlib widget``, else a PNG of the canvas's buffer re-displayed in an Output widget.
"""

from __future__ import annotations

import base64
import sys
import threading
import time
import traceback
from collections import deque
from collections.abc import Mapping
from typing import Any

import ipywidgets as widgets

from ccbook.core._lru import Lru
from ccbook.errors import CcbookError, InvalidInput
from ccbook.views._blit import Blitter
from ccbook.views._canvas import (
    PANEL_DPI,
    PANEL_SIZE,
    in_kernel,
    interactive_backend,
    message_sent,
    panel_figure,
    png_bytes,
    prepare_draw,
)
from ccbook.views._controls import Control, find_hint
from ccbook.views._feasibility import feasibility_grid, map_html
from ccbook.views._snapshot import snapshot_html
from ccbook.views._status import STATUS_HEIGHT, setting_text, state_of, status_html

__all__ = ["ExplorePanel", "explore"]

#: how many updates' timestamps a panel keeps (:attr:`ExplorePanel.trace`)
TRACE_LENGTH = 64

#: seconds after which the panel sends its last frame again (a lost frame repaired: _send_again_later)
RESEND_S = 0.3

#: ipympl's handlers of the browser's requests that draw or resize the canvas (run under the panel's lock)
_CANVAS_HANDLERS = ("draw", "refresh", "resize", "set_device_pixel_ratio", "set_dpi_ratio")


#: the status line's heading for each error kind: a value that is not admissible is not "infeasible"
_ERROR_TITLES = {"bad_input": "Invalid input", "infeasible": "Infeasible"}


class ExplorePanel:
    """An Explore panel for one case.

    Parameters
    ----------
    case : ccbook.cases.Case
        The case whose parameters become sliders (the panel reads it, it never imports ``cases``).
    figsize : (float, float), optional
        At most 8.4 in wide (840 px at 100 dpi); default ``case.explore_figsize``.
    coalesce : bool, optional
        Solve on a worker thread, only the latest setting (see the module docstring); default: inside a
        Jupyter kernel. Without it every change is solved at once, in the caller's thread.
    **overrides
        Starting values of any case parameter (sliders included).

    Attributes
    ----------
    fixed : dict
        The values of the parameters without a widget (and the widgets' starting values).
    controls : dict of str → Control
        ``controls[name].value`` reads or sets a parameter's widget.
    status : ipywidgets.HTML
    fig : matplotlib Figure
    result : object
        What ``explore_compute`` (or a first stage) returned for the last feasible setting (the one drawn).
    error : CcbookError or None
        Why the current setting has no design, if it has none.
    state : str
        ``"certified"``, ``"not certified"``, ``"infeasible"`` or ``"invalid"`` (and ``"certifying"``
        between the two stages of a two-stage case).
    solves : int
        How many settings the panel has solved (``explore_compute`` calls).
    blitter : ccbook.views._blit.Blitter
        Redraws the figure (it counts full draws and blits).
    trace : collections.deque of dict
        The last ``TRACE_LENGTH`` updates' timestamps (epoch seconds, ``time.time``): ``sent`` (the
        browser sent the move's message; None outside a kernel), ``received`` (the kernel handled it),
        ``start``, ``computed`` (``explore_compute`` returned), ``rendered`` (the artists moved),
        ``status`` (the status line handed to the kernel's IOPub thread), ``drawn`` (the canvas drawn;
        ``whole``: drawn whole, not blitted) and ``image`` (the picture sent); ``solver`` is the
        solver's own time (s).
    map_button, map_progress, map_view : ipywidgets or None
        The feasibility map's button, progress bar and table (cases with ``explore_map``).
    widget : ipywidgets.VBox
    """

    def __init__(self, case, figsize=None, coalesce=None, **overrides):
        self.case = case
        self.coalesce = in_kernel() if coalesce is None else bool(coalesce)
        self.solves = 0
        self._lock = threading.RLock()  # the figure: one drawer at a time (the worker, ipympl's handlers)
        self._frames = 0  # frames sent to the browser (the last one is sent again: _send_again_later)
        self._pending = threading.Lock()  # guards _moved and _worker
        self._moved, self._worker = False, None
        self.trace: deque = deque(maxlen=TRACE_LENGTH)
        self._arrival: tuple = (None, None)  # (sent, received) of the latest move
        self._marks: dict = {}  # the timestamps of the update under way
        setting = self.case.parse(overrides)
        self.fixed = dict(setting)
        self.controls = {p.name: Control(p, setting[p.name]) for p in self.case.slider_params()}
        room = widgets.Layout(height=STATUS_HEIGHT, overflow="auto", width="100%")  # the panel never jumps
        self.status = widgets.HTML(layout=room)
        self.status.add_class("ccbook-status")
        for name, control in self.controls.items():
            control.box.add_class(f"ccbook-control-{name}")
        self.interactive = interactive_backend()
        self.fig = self._figure(figsize)
        self.blitter = Blitter(self.fig)
        self.artists = self.case.explore_figure(self.fig, setting)
        self.output = None if self.interactive else widgets.Output()
        self.result = None
        self._finished = None  # the last final result (explore_stages's ``previous``)
        self.error: CcbookError | None = None
        self.state = "infeasible"
        self._maps = Lru(8)  # the feasibility maps of the last settings of the other parameters
        self._layout: dict = {}
        self._map_widgets()
        for control in self.controls.values():
            control.observe(self._changed)
        self.update()
        view = self.fig.canvas if self.interactive else self.output
        rows = [
            widgets.HBox(
                [c.box for c in self.controls.values()], layout=widgets.Layout(flex_flow="row wrap")
            ),
            self.status,
            view,
        ]
        if self.map_button is not None:
            rows.append(widgets.VBox([widgets.HBox([self.map_button, self.map_progress]), self.map_view]))
        self.widget = widgets.VBox(rows, layout=widgets.Layout(max_width="840px"))

    def _figure(self, figsize):
        figsize = figsize or getattr(self.case, "explore_figsize", PANEL_SIZE)
        if self.interactive:
            import matplotlib.pyplot as plt

            panel_figure(figsize)  # checks the width
            with plt.ioff():
                fig = plt.figure(figsize=figsize, dpi=PANEL_DPI, layout="constrained")
            # no pyplot auto-draw: under %matplotlib widget (interactive) every artist a render moves would
            # send the browser a "draw" event (a whole redraw it asks the kernel for, before the status
            # line); the panel draws once, when everything has moved (_redraw)
            fig.stale_callback = None
            fig.canvas.header_visible = False
            fig.canvas.toolbar_visible = False
            fig.canvas.add_class("ccbook-canvas")
            for name in _CANVAS_HANDLERS:
                handler = getattr(fig.canvas, f"handle_{name}", None)
                if handler is not None:  # a browser's request draws under the panel's lock
                    setattr(fig.canvas, f"handle_{name}", self._locked(handler))
            return fig
        return panel_figure(figsize)

    def _locked(self, handler):
        def run(*args, **kwargs):
            with self._lock:
                return handler(*args, **kwargs)

        return run

    def values(self) -> dict[str, Any]:
        """The current parameter values: fixed ones and the sliders'."""
        current = dict(self.fixed)
        current.update({name: control.value for name, control in self.controls.items()})
        return current

    def setting(self, values=None) -> str:
        """The active sliders' names and values, as the sliders show them."""
        values = self.values() if values is None else values
        names = [
            n for n, c in self.controls.items() if c.param.slider is not None and c.param.is_active(values)
        ]
        return setting_text(values, names)

    def _changed(self, change) -> None:
        self._arrival = (message_sent(), time.time())
        if not self.coalesce:
            self.update()
            return
        with self._pending:
            self._moved = True
            if self._worker is None:
                self._worker = threading.Thread(target=self._work, name="ccbook-panel", daemon=True)
                self._worker.start()

    def _next_move(self) -> bool:
        """Take the pending move, or retire the worker in the same locked step (no move is lost between)."""
        with self._pending:
            if not self._moved:
                self._worker = None
                return False
            self._moved = False
            return True

    def _work(self) -> None:
        """Solve the latest setting until no move came in meanwhile (the coalescing worker).

        Each pass takes one pending move; the loop ends when a pass finds none, so it runs only as long as
        the reader keeps moving.
        """
        try:
            while self._next_move():
                self.update()
        except Exception as exc:  # a bug, not a setting: say so where the student looks, and in the log
            with self._pending:
                self._worker = None
            traceback.print_exc(file=sys.__stderr__)
            self.status.value = status_html("invalid", self.setting(), f"unexpected error {exc!r}")

    def wait(self, timeout: float = 60.0) -> bool:
        """Wait (at most ``timeout`` s) until no solve is under way or pending; returns whether none is."""
        deadline = time.monotonic() + timeout
        while True:
            with self._pending:
                worker = self._worker
            if worker is None:
                return True
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            worker.join(left)

    def update(self) -> bool:
        """Re-solve and redraw for the current values; returns whether the setting was feasible.

        (True also for a setting that a newer move superseded before its design was known.)

        A case with ``explore_stages(setting, previous)`` (``previous``: the last result of a finished
        setting, or None) is drawn in stages: the ``first`` result it returns at once (or each result of
        an iterator ``first``, in turn, each computed after the one before is drawn), in the state
        ``"certified"`` only if that result's ``state`` says so (a certificate checked at this setting),
        else ``"certifying"``; then ``rest()``, the final result, as any case's. Under coalescing, a
        move that comes meanwhile supersedes the setting: no later stage is computed or drawn, and
        the worker's next pass takes the latest setting. A setting ``rest`` finds infeasible
        draws the last finished result again (the last good drawing).
        """
        start = time.perf_counter()
        sent, received = self._arrival
        self._marks = {"sent": sent, "received": received, "start": time.time()}
        self.trace.append(self._marks)
        self.solves += 1
        values = self.values()
        for control in self.controls.values():
            control.sync(values)
        drawn = None
        try:
            first, rest = self._stages(values)
            for drawn in _first_stages(first):  # each computed after the one before is drawn
                self._show(drawn, start, final=False)
                if self._superseded():
                    return True
            result = rest()
            self._marks["computed"] = time.time()
        except InvalidInput as exc:
            self._fail(drawn, exc, "invalid", values)
            return False
        except CcbookError as exc:
            self._fail(drawn, exc, "infeasible", values)
            return False
        if self._superseded():
            return True  # a newer setting came: its own pass draws it, this result is stale
        self._show(result, start, final=True)
        self._show_map(values)
        return True

    def _stages(self, values):
        """``(first, rest)``: the case's ``explore_stages``, else (None, its ``explore_compute``)."""
        staged = getattr(self.case, "explore_stages", None)
        if staged is None:
            return None, lambda: self.case.explore_compute(values)
        return staged(values, self._finished)

    def _superseded(self) -> bool:
        """Whether a move came after this pass began (only the coalescing worker sees that)."""
        with self._pending:
            return self.coalesce and self._moved

    def _show(self, result, start: float, *, final: bool) -> None:
        """Draw ``result`` and write its status line (the state of a first stage: module notes)."""
        with self._lock:  # the figure, which ipympl may be drawing for the browser meanwhile
            text = self.case.explore_render(self.artists, result)
            self._marks["rendered"] = time.time()
            self.result, self.error = result, None
            design = result["design"]
            if final:
                self.state, self._finished = state_of(design), result
            else:
                self.state = "certified" if result.get("state") == "certified" else "certifying"
            took = f"{'solve' if final else 'check'} {1e3 * design.solve_time:.1f} ms"
            timing = f"{took}, update {1e3 * (time.perf_counter() - start):.0f} ms"
            failed = design.failures() if final else ()
            self.status.value = status_html(self.state, "", text, failed, timing=timing)
            self._marks.update(status=time.time(), solver=design.solve_time)
            self._redraw()  # after the status line, which the browser then shows while the picture comes

    def _fail(self, drawn, exc, state: str, values) -> None:
        """The status of a setting without a design; a first stage drawn gives way to the last good one."""
        if drawn is not None and self._finished is not None:
            with self._lock:
                self.case.explore_render(self.artists, self._finished)
                self.result = self._finished
                self._redraw()
        self.error, self.state = exc, state
        if state == "invalid":
            self.status.value = status_html("invalid", self.setting(values), str(exc))
            return
        detail = f"{exc.case}: {exc.reason}" if hasattr(exc, "reason") else str(exc)
        self.status.value = status_html("infeasible", self.setting(values), detail)
        hint = find_hint(self.case, values, list(self.controls.values()))
        if hint:
            self.status.value = status_html("infeasible", self.setting(values), detail, hint=hint)
        self._show_map(values)

    def _redraw(self) -> None:
        """Draw (blitting when the background still holds) and show the picture at once."""
        again = prepare_draw(self.fig, self._layout)
        canvas = self.fig.canvas
        if self.interactive and getattr(canvas, "syncing_data_url", False):
            canvas.draw_idle()  # no browser has shown the canvas yet: it draws it when it does
            return
        self._marks["whole"] = self.blitter.draw(force=again)
        self._marks["drawn"] = time.time()
        if self.interactive:
            # each frame whole, not a diff against the last one sent: the browser drops a frame that a newer
            # one replaces while it is still decoding, and after a dropped diff the picture would stay stale
            canvas._force_full = True
            canvas.blit(self.fig.bbox)  # ipympl sends the picture now
            self._marks["image"] = time.time()
            self._send_again_later()
            return
        # one assignment of the Output's outputs: the way ipywidgets documents to show from any thread
        picture = base64.b64encode(png_bytes(self.fig)).decode("ascii")
        data = {"image/png": picture, "text/plain": "<the panel's picture>"}
        self.output.outputs = ({"output_type": "display_data", "data": data, "metadata": {}},)
        self._marks["image"] = time.time()

    def _send_again_later(self) -> None:
        """Send the last frame once more after :data:`RESEND_S`, unless a newer one was sent meanwhile.

        ipympl's front end keeps one image: a frame that arrives while the one before is still decoding
        replaces it, and a frame can be lost so (a status line with no new picture, about 1 move in 100
        in the browser test). The same whole frame sent again a moment later repairs that; when nothing was
        lost it draws the same pixels.
        """
        self._frames += 1
        frame = self._frames

        def again():
            with self._lock:
                if frame == self._frames:
                    canvas = self.fig.canvas
                    canvas._force_full = True
                    canvas.blit(self.fig.bbox)

        timer = threading.Timer(RESEND_S, again)
        timer.daemon = True
        timer.start()

    # The feasibility map: on a button, with a progress bar, kept per setting.
    def _map_widgets(self) -> None:
        spec = getattr(self.case, "explore_map", None)
        self.map_spec = spec
        self.map_button = self.map_progress = self.map_view = None
        if spec is None:
            return
        self.map_button = widgets.Button(
            description=f"Map designs over ({spec['x']}, {spec['y']})",
            tooltip="solve the design on the whole grid (not part of a slider move)",
            layout=widgets.Layout(width="auto"),
        )
        self.map_progress = widgets.IntProgress(min=0, max=len(spec["x_values"]) * len(spec["y_values"]))
        self.map_view = widgets.HTML()
        self.map_button.on_click(lambda _: self.compute_map())

    def _map_key(self, values) -> tuple:
        skip = {self.map_spec["x"], self.map_spec["y"], *getattr(self.case, "design_free", ())}
        return tuple((k, str(v)) for k, v in sorted(values.items()) if k not in skip)

    def compute_map(self):
        """Solve the map for the current setting (kept, so moving the map's own axes costs nothing)."""
        if self.map_spec is None:
            return None
        values, spec = self.values(), self.map_spec

        def solve():
            self.map_progress.value = 0

            def progress(done, total):
                self.map_progress.value = done

            setting = self.case.parse(values)
            return feasibility_grid(
                self.case,
                setting,
                spec["x"],
                spec["x_values"],
                spec["y"],
                spec["y_values"],
                progress=progress,
            )

        grid = self._maps.get(self._map_key(values), solve)
        self._show_map(values)
        return grid

    def _show_map(self, values) -> None:
        if self.map_spec is None:
            return
        spec, grid = self.map_spec, self._maps.peek(self._map_key(values))
        if grid is None:
            self.map_view.value = (
                "<i style='font-size:85%'>The map is out of date for this setting: press the button.</i>"
            )
            self.map_progress.value = 0
            return
        self.map_progress.value = self.map_progress.max
        self.map_view.value = map_html(grid, spec["x"], spec["x_values"], spec["y"], spec["y_values"], values)

    def snapshot_html(self) -> str:
        """The panel as static HTML (status line and a PNG of the drawing), see :func:`snapshot_html`."""
        with self._lock:
            return snapshot_html(self.fig, self.status.value)

    def _repr_mimebundle_(self, **kwargs):
        bundle = dict(self.widget._repr_mimebundle_(**kwargs))
        bundle["text/html"] = self.snapshot_html()
        return bundle


def _first_stages(first):
    """The first stages of ``explore_stages``: none (None), one (a result mapping) or an iterator's."""
    if first is None:
        return ()
    return (first,) if isinstance(first, Mapping) else first


def explore(case, **overrides) -> ExplorePanel:
    """The Explore panel of a case object (``ccbook.explore_case`` takes a case name too)."""
    return ExplorePanel(case, **overrides)
