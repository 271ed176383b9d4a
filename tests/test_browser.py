"""A real browser: JupyterLab and Voila on 127.0.0.1, driven by Playwright in Debian's headless Chromium.

Every chapter notebook's Explore panel (00, 02-08) is made in one notebook, one cell per panel as its
chapter makes it (the chapter's own notebook, run whole, is nbval's business), run in one kernel; each
panel is then moved ten times by typing a slider value into the slider's number box, and each move
must change the status line and the picture. The time from the key release to the new status line and
to the new picture is printed per panel, median and worst (a figure, not an assertion: the README's
browser table), and beside it a breakdown: the kernel's timestamps of each move's update
(``ExplorePanel.trace``, written to a file by the notebook) joined with the browser's times. The
pendulum's panel is then asked for an infeasible setting: the message appears and the kernel is alive.
``-m renderers`` compares the renderers on one panel (the README's renderer table). Without Chromium the
tests are skipped with the command that installs it.
"""

import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from statistics import median

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
IDLE = '.jp-Notebook-ExecutionIndicator[data-status="idle"]'

pytestmark = [
    pytest.mark.skipif(
        not Path(CHROMIUM).exists(),
        reason="needs Debian's chromium: apt-get install -y chromium (see .ci/run)",
    ),
]
sync_api = pytest.importorskip(
    "playwright.sync_api", reason="needs playwright: pip install -r environment.txt"
)


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@contextmanager
def _server(args, url, log_path):
    """Start a local server, wait (bounded) until ``url`` answers, stop it afterwards."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    with open(log_path, "w") as log:
        proc = subprocess.Popen([sys.executable, "-m", *args], stdout=log, stderr=subprocess.STDOUT, env=env)
        try:
            for _ in range(240):
                if proc.poll() is not None:
                    pytest.fail(f"{args[0]} exited early; see {log_path}")
                try:
                    urllib.request.urlopen(url, timeout=1)
                    break
                except OSError:
                    time.sleep(0.25)
            else:
                pytest.fail(f"{args[0]} did not answer within 60 s; see {log_path}")
            yield
        finally:
            proc.terminate()
            try:
                proc.wait(15)
            except subprocess.TimeoutExpired:
                proc.kill()


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield chromium
        chromium.close()


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """JupyterLab serving a temporary folder, where each test writes the notebook it opens."""
    port, token = _free_port(), secrets.token_hex(16)
    served = tmp_path_factory.mktemp("served")
    args = [
        "jupyter",
        "lab",
        "--no-browser",
        "--allow-root",
        "--ip=127.0.0.1",
        f"--port={port}",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={served}",
        "--LabApp.news_url=",
        f"--LabApp.workspaces_dir={tmp_path_factory.mktemp('workspaces')}",  # not the user's saved tabs
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ]
    log = tmp_path_factory.mktemp("lab") / "lab.log"
    with _server(args, f"http://127.0.0.1:{port}/api/status?token={token}", log):
        yield f"http://127.0.0.1:{port}", token, served


def _run_all(page):
    """Run every cell (retrying once if no cell starts) and wait until the kernel is idle again."""
    page.wait_for_selector(IDLE, state="attached", timeout=120_000)
    for _ in range(2):
        page.click("li.lm-MenuBar-item:has-text('Run')")
        page.click("li.lm-Menu-item:has-text('Run All Cells')")
        try:
            page.wait_for_selector(".ccbook-status", timeout=90_000)
            break
        except sync_api.TimeoutError:
            continue
    page.wait_for_selector(IDLE, state="attached", timeout=180_000)


# In-page watcher of one move: from the release of the Enter key in the slider's number box to the first
# frame whose status text, and the first frame whose picture, differ from before the move. The picture
# is the panel's canvas (ipympl: a sample of its pixels), its image (a PNG in an Output widget) or the
# SVG paths of a browser-side renderer (their "d" attributes).
PICTURE = """const picture = pictureSel => {
        const els = document.querySelectorAll(pictureSel);
        if (els.length === 0) { return ""; }
        const el = els[0];
        if (el.tagName === "IMG") { return el.getAttribute("src") || ""; }
        if (el.tagName !== "CANVAS") { return Array.from(els, e => e.getAttribute("d")).join("|"); }
        const data = el.getContext("2d").getImageData(0, 0, el.width, el.height).data;
        let sum = 0;
        for (let i = 0; i < data.length; i += 7) { sum = (sum * 31 + data[i]) % 2147483647; }
        return String(sum);
    };
"""

WATCH = (
    """([statusSel, pictureSel, pending]) => {
    """
    + PICTURE
    + """
    const w = {release: null, status: null, picture: null, final: null, epoch: null};
    const settled = now => !(pending && new RegExp(pending).test(now));
    window.__ccbookMove = w;
    const text = document.querySelector(statusSel).innerText, before = picture(pictureSel);
    const onKey = e => {
        if (e.key === "Enter" && w.release === null) {
            w.release = performance.now();
            w.epoch = Date.now();  // the system clock, as the kernel's time.time() and the messages' dates
        }
    };
    document.addEventListener("keyup", onKey, true);
    const tick = now => {
        if (w.release !== null) {
            const shown = document.querySelector(statusSel).innerText;
            if (w.status === null && shown !== text) { w.status = now - w.release; }
            if (w.final === null && shown !== text && settled(shown)) { w.final = now - w.release; }
            if (w.picture === null && picture(pictureSel) !== before) { w.picture = now - w.release; }
        }
        const open = w.status === null || w.picture === null || w.final === null;
        if (open && (w.release === null || now - w.release < 60000)) {
            requestAnimationFrame(tick);
        } else { document.removeEventListener("keyup", onKey, true); }
    };
    requestAnimationFrame(tick);
}"""
)

# Before a move: wait (at most 30 s) until the status text and the picture have stayed the same for
# ``quiet`` ms, so a late update of the move before is not taken for this move's.
SETTLE = (
    """async ([statusSel, pictureSel, quiet]) => {
    """
    + PICTURE
    + """
    const state = () => document.querySelector(statusSel).innerText + "#" + picture(pictureSel);
    let last = state(), since = performance.now();
    const start = since;
    while (performance.now() - since < quiet && performance.now() - start < 30000) {
        await new Promise(done => setTimeout(done, 100));
        const now = state();
        if (now !== last) { last = now; since = performance.now(); }
    }
}"""
)

DONE = "() => ['status', 'picture', 'final'].every(k => window.__ccbookMove[k] !== null)"


def _set_readout(page, name, value, within=""):
    """Type a value into the number box beside the slider (what a student does for an exact value)."""
    box = page.locator(f"{within} .ccbook-control-{name} input".strip()).first
    box.scroll_into_view_if_needed()
    box.fill(str(value))
    box.press("Enter")


@dataclass(frozen=True)
class Panel:
    """The Explore panel of a chapter notebook, as the notebook makes it, and the moves the test makes.

    ``values`` are settings of ``slider`` that have a design (visited in turn, each one once, so every
    move changes the picture); ``bad`` a value without one (the message is checked) or None;
    ``pending`` (a two-stage panel) a pattern of its first stage's status line: the move's certificate
    state is the first status line after the release that does not match it.
    """

    notebook: str
    case: str
    slider: str
    values: tuple
    figsize: tuple | None = None
    backend: str = "widget"
    bad: float | None = None
    pending: str | None = None

    @property
    def within(self) -> str:
        """The CSS class the notebook gives this panel's widget (the page shows every panel)."""
        return f".under-test-{self.case}"

    @property
    def trace(self) -> str:
        """The file (in the served folder) where the kernel writes this panel's updates' timestamps."""
        return f"trace-{self.case}.jsonl"

    def cell(self) -> str:
        """The notebook's cell of this panel: as the chapter makes it, in the chapter's backend, traced."""
        size = "" if self.figsize is None else f", figsize={self.figsize}"
        return (
            f"%matplotlib {self.backend}\n"
            f"panel = explore_case({self.case!r}{size})\n"
            f"panel.widget.add_class({self.within[1:]!r})\n"
            f"traced(panel, {self.trace!r})\n"
            "panel"
        )


def _steps(start, step, count):
    return tuple(round(start + k * step, 6) for k in range(count))


#: every chapter notebook's Explore panel (00 and 02 show the same saturation-demo panel; 07 shows
#: umr-lemniscate, umr-sine is the same panel on the other reference), each moved MOVES times
MOVES = 10
PANELS = [
    Panel("00, 02", "saturation-demo", "u_max", _steps(1.05, 0.05, MOVES)),
    Panel("03", "pendulum", "u_max", _steps(5.5, 0.1, MOVES), bad=2.0),
    Panel("04", "ip-example", "u_max", _steps(3.0, 0.25, MOVES), pending="being solved"),
    Panel("05", "et-example", "u_max", _steps(1.9, 0.1, MOVES)),
    Panel("06", "omr", "v_max", _steps(2.5, 0.1, MOVES), figsize=(8.4, 3.0)),
    Panel("07", "umr-lemniscate", "v_max", _steps(0.75, 0.05, MOVES)),
    Panel("07", "umr-sine", "v_max", _steps(0.75, 0.05, MOVES)),
    Panel("08", "umr-et", "v_max", _steps(0.6, 0.05, MOVES), figsize=(8.4, 4.0), backend="inline"),
]


# The kernel's side of the breakdown: after each update of a panel, the panel's timestamps of it
# (``ExplorePanel.trace``) and the spans of the simulations it ran (the case's ``_run``, timed by this
# test's notebook only) as one JSON line of a file the test reads.
TRACE_SETUP = """import json, time


def traced(panel, path):
    runs, run, update = [], panel.case._run, panel.update

    def timed_run(*args, **kwargs):
        begin = time.time()
        try:
            return run(*args, **kwargs)
        finally:
            runs.append((begin, time.time()))

    def traced_update():
        runs.clear()
        try:
            return update()
        finally:
            with open(path, "a") as out:
                out.write(json.dumps(dict(panel.trace[-1], runs=list(runs))) + "\\n")

    panel.case._run, panel.update = timed_run, traced_update
"""

#: the breakdown's columns: (heading, the ms of one move from the release and that move's first update)
BREAKDOWN = (
    ("msg sent", lambda r, u: _since(r, u.get("sent"))),
    ("received", lambda r, u: _since(r, u["received"])),
    ("start", lambda r, u: _since(r, u["start"])),
    ("solve", lambda r, u: _minus(_span(u, "start", "computed"), _simulated(u))),
    ("simulate", lambda r, u: _simulated(u)),
    ("render", lambda r, u: _span(u, "computed", "rendered")),
    ("status sent", lambda r, u: _since(r, u.get("status"))),
    ("draw", lambda r, u: _span(u, "status", "drawn")),
    ("image sent", lambda r, u: _since(r, u.get("image"))),
)


def _minus(a, b):
    return None if a is None else a - b


def _since(release_ms, stamp):
    return None if stamp is None else 1e3 * stamp - release_ms


def _span(update, begin, end):
    if update.get(begin) is None or update.get(end) is None:
        return None
    return 1e3 * (update[end] - update[begin])


def _simulated(update):
    return 1e3 * sum(end - begin for begin, end in update["runs"])


def _breakdown(panel: Panel, moves, updates) -> str:
    """One row of the breakdown: medians over the moves, ms (from the key release unless a span).

    Each move's updates are those the kernel received after its release and before the next move's;
    the row times the first, counts them all, and how many moves drew the figure whole.
    """
    releases = [m[3] for m in moves] + [float("inf")]
    cells, counts, whole = {name: [] for name, _ in BREAKDOWN}, [], 0
    for (*_, release), following in zip(moves, releases[1:]):
        mine = [u for u in updates if release - 100 <= 1e3 * u["received"] < following - 100]
        counts.append(len(mine))
        if not mine:
            continue
        whole += bool(mine[0].get("whole"))
        for name, column in BREAKDOWN:
            value = column(release, mine[0])
            if value is not None:
                cells[name].append(value)
    shown = {"status shown": [m[0] for m in moves], "picture shown": [m[1] for m in moves]}
    order = [*list(cells)[:7], "status shown", "draw", "image sent", "picture shown"]
    values = {**cells, **shown}
    text = [f"{median(values[k]):.0f}" if values[k] else "-" for k in order]
    return f"| {panel.case} | {' | '.join(text)} | {whole}/{len(moves)} | {min(counts)}-{max(counts)} |"


BREAKDOWN_HEADER = (
    "| panel | msg sent | received | start | solve | simulate | render | status sent | status shown "
    "| draw | image sent | picture shown | drawn whole | updates/move |"
)


def _notebook(folder: Path, cells, name: str) -> str:
    """A notebook of the given cells, written where JupyterLab serves it."""
    import nbformat

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nb.metadata["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    nbformat.write(nb, folder / name)
    return name


def _stop_kernels(base, token):
    """Shut down every kernel the served notebooks started (closing a tab leaves its kernel running)."""
    with urllib.request.urlopen(f"{base}/api/sessions?token={token}", timeout=10) as answer:
        sessions = json.load(answer)
    for session in sessions:
        url = f"{base}/api/sessions/{session['id']}?token={token}"
        urllib.request.urlopen(urllib.request.Request(url, method="DELETE"), timeout=30).close()


def _picture_selector(panel: Panel) -> str:
    return ".ccbook-canvas canvas" if panel.backend == "widget" else ".jp-OutputArea-output img"


def _move(page, panel: Panel, value, within="", picture=None, before=(0.0, 0.0)) -> tuple:
    """One move; release → new status, → new picture, → certificate state (ms), and the release (epoch ms).

    ``before`` is what the move before took: the panel must have been quiet for longer than that
    (1.5 times, at least 0.4 s, at most 3 s) before this move starts.
    """
    picture = picture or _picture_selector(panel)
    selectors = [f"{within} .ccbook-status".strip(), f"{within} {picture}".strip()]
    page.evaluate(SETTLE, [*selectors, min(3000.0, max(400.0, 1.5 * max(before[:3])))])
    page.evaluate(WATCH, [*selectors, panel.pending])
    _set_readout(page, panel.slider, value, within)
    try:
        page.wait_for_function(DONE, timeout=90_000)
    except sync_api.TimeoutError:
        seen = page.evaluate("() => JSON.stringify(window.__ccbookMove)")
        status = page.locator(f"{within} .ccbook-status".strip()).first.inner_text()
        pytest.fail(f"{panel.case}: {panel.slider} = {value}: no new status and picture ({seen}): {status}")
    times = page.evaluate(
        "() => ['status', 'picture', 'final', 'epoch'].map(key => window.__ccbookMove[key])"
    )
    page.wait_for_selector(IDLE, state="attached", timeout=60_000)
    return tuple(times)


def _row(panel: Panel, times) -> str:
    status, picture = sorted(t[0] for t in times), sorted(t[1] for t in times)
    row = (
        f"| {panel.notebook} | {panel.case} | {panel.slider} | {len(times)} | "
        f"{median(status):.0f} / {status[-1]:.0f} | {median(picture):.0f} / {picture[-1]:.0f} |"
    )
    final = sorted(t[2] for t in times)
    return (
        row if panel.pending is None else f"{row} certificate state {median(final):.0f} / {final[-1]:.0f} |"
    )


@pytest.fixture(scope="module")
def panels_page(browser, lab):
    """One notebook, one kernel: a cell per panel (the chapter's own notebooks run whole under nbval)."""
    base, token, served = lab
    cells = ["from ccbook import explore_case", TRACE_SETUP] + [panel.cell() for panel in PANELS]
    name = _notebook(served, cells, "panels.ipynb")
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    try:
        page.goto(f"{base}/lab/tree/{name}?reset&token={token}")  # this notebook alone: no restored tabs
        _run_all(page)
        page.wait_for_selector(f"{PANELS[-1].within} .ccbook-status", state="attached", timeout=300_000)
        page.wait_for_selector(IDLE, state="attached", timeout=300_000)
        yield page, served
    finally:
        page.close()
        _stop_kernels(base, token)


def _updates(path: Path) -> list[dict]:
    """The kernel's traced updates of a panel (one JSON object a line)."""
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


@pytest.mark.parametrize("panel", PANELS, ids=[p.case for p in PANELS])
def test_every_panel_redraws_in_the_browser(panels_page, panel, printed):
    """Ten moves of one panel: each changes the status line and the picture; the times are printed.

    The printed row is the README's browser table: median / worst ms from the key release to the new
    status line and to the new picture. A figure, not an assertion.
    """
    page, served = panels_page
    # the picture in view: JupyterLab may not render an ipympl canvas off screen, and a canvas that no
    # browser has shown draws only when it is shown
    page.locator(f"{panel.within} {_picture_selector(panel)}").first.scroll_into_view_if_needed()
    times = [(0.0, 0.0, 0.0, 0.0)]
    for value in panel.values:
        times.append(_move(page, panel, value, panel.within, before=times[-1]))
    times = times[1:]
    assert all(None not in move for move in times)
    if panel is PANELS[0]:
        printed(
            "[browser] | notebook | panel | slider | moves | status ms (median / worst) "
            "| picture ms (median / worst) |"
        )
    printed(f"[browser] {_row(panel, times)}")
    if panel is PANELS[0]:
        printed(f"[breakdown] {BREAKDOWN_HEADER}")
    printed(f"[breakdown] {_breakdown(panel, times, _updates(served / panel.trace))}")
    if panel.bad is not None:
        _set_readout(page, panel.slider, panel.bad, panel.within)
        page.wait_for_function(
            "sel => /nfeasible|not certified|nvalid/.test(document.querySelector(sel).innerText)",
            arg=f"{panel.within} .ccbook-status",
            timeout=60_000,
        )
        page.wait_for_selector(IDLE, state="attached", timeout=30_000)
        assert "Dead" not in page.locator(".jp-StatusBar-Item").all_inner_texts().__str__()


# The renderers compared on one panel in one run (README, "Live in the browser"): a panel four times in
# one notebook, each its own slider, moved in turn to the same settings.
RENDERER_SETUP = """%matplotlib widget
import ipywidgets as widgets
from ccbook import get_case
from ccbook.views._canvas import prepare_draw
from ccbook.views._panel import ExplorePanel

case = get_case(CASE)


class AsBefore(ExplorePanel):
    # the redraw before blitting: draw_idle, then the browser asks the kernel for the picture
    def _redraw(self):
        prepare_draw(self.fig, self._layout)
        self.fig.canvas.draw_idle()


def fewer_pixels(panel, dpi=75):
    panel.fig.set_dpi(dpi)  # 8.4 in at 75 dpi: 630 px wide
    return panel


def boxed(panel, name):
    box = widgets.VBox([widgets.HTML(f"<b>{name}</b>"), panel.widget])
    box.add_class(f"variant-{name}")
    return box


variants = {
    "as-before": AsBefore(case),
    "blit": ExplorePanel(case),
    "blit-75dpi": fewer_pixels(ExplorePanel(case)),
}
"""

# bqplot draws the panel's lines in the browser from their arrays (the kernel computes and moves the
# matplotlib artists as for every panel, draws no pixels and sends the arrays)
RENDERER_BQPLOT = """import bqplot as bq
from matplotlib.colors import to_hex


class InBrowser(ExplorePanel):
    def _redraw(self):
        if not hasattr(self, "marks"):
            self.scales = [(bq.LinearScale(), bq.LinearScale()) for _ in self.fig.axes]
            self.figures = [
                bq.Figure(marks=[], axes=[bq.Axis(scale=sx), bq.Axis(scale=sy, orientation="vertical")],
                          fig_margin=dict(top=10, bottom=30, left=45, right=5),
                          layout=widgets.Layout(width=f"{840 // len(self.fig.axes)}px", height="360px"))
                for sx, sy in self.scales
            ]
            self.marks = [[] for _ in self.fig.axes]
        for ax, (sx, sy), figure, marks in zip(self.fig.axes, self.scales, self.figures, self.marks):
            lines = [line for line in ax.get_lines() if line.get_visible()]
            while len(marks) < len(lines):
                marks.append(bq.Lines(x=[0.0], y=[0.0], scales={"x": sx, "y": sy}))
            with figure.hold_sync():
                (sx.min, sx.max), (sy.min, sy.max) = map(float, ax.get_xlim()), map(float, ax.get_ylim())
                for line, mark in zip(lines, marks):
                    xy = line.get_xydata()
                    with mark.hold_sync():
                        mark.x, mark.y = xy[:, 0], xy[:, 1]
                        mark.colors = [to_hex(line.get_color())]
                        mark.stroke_width = float(line.get_linewidth())
                if len(figure.marks) != len(marks):
                    figure.marks = list(marks)


browser_side = InBrowser(case)
rows = list(browser_side.widget.children)
rows[2] = widgets.HBox(browser_side.figures)
browser_side.widget.children = rows
variants["bqplot"] = browser_side
"""

RENDERER_SHOW = "widgets.VBox([boxed(panel, name) for name, panel in variants.items()])"


@pytest.mark.renderers
@pytest.mark.parametrize("panel", [PANELS[1], PANELS[5]], ids=["pendulum", "umr-lemniscate"])
def test_renderers_compared_on_one_panel(browser, lab, panel, printed):
    """A panel drawn by ipympl as before, ipympl blitting at 100 and at 75 dpi, and bqplot.

    Moves interleaved (each setting shown by every renderer in turn), ten per renderer; the medians are
    the README's renderer table. bqplot joins when it is installed (it is not in environment.txt).
    """
    from importlib.util import find_spec

    base, token, served = lab
    setup = RENDERER_SETUP.replace("CASE", repr(panel.case))
    cells = [setup] + ([RENDERER_BQPLOT] if find_spec("bqplot") else []) + [RENDERER_SHOW]
    name = _notebook(served, cells, f"renderers_{panel.case}.ipynb")
    pictures = {"as-before": ".ccbook-canvas canvas", "blit": ".ccbook-canvas canvas"}
    pictures |= {"blit-75dpi": ".ccbook-canvas canvas", "bqplot": "svg path.line"}
    names = list(pictures) if find_spec("bqplot") else list(pictures)[:3]
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    try:
        page.goto(f"{base}/lab/tree/{name}?reset&token={token}")
        _run_all(page)
        times = {name: [] for name in names}
        for value in panel.values:
            for name in names:
                within = f".variant-{name}"
                page.locator(f"{within} .ccbook-status").first.scroll_into_view_if_needed()
                before = times[name][-1] if times[name] else (0.0, 0.0)
                times[name].append(_move(page, panel, value, within, pictures[name], before))
        header = "| renderer | moves | status ms (median / worst) | picture ms (median / worst) |"
        printed(f"[renderers] {panel.case} {header}")
        for name, rows in times.items():
            status, picture = sorted(t[0] for t in rows), sorted(t[1] for t in rows)
            printed(
                f"[renderers] | {name} | {len(rows)} | {median(status):.0f} / {status[-1]:.0f} | "
                f"{median(picture):.0f} / {picture[-1]:.0f} |"
            )
    finally:
        page.close()
        _stop_kernels(base, token)


def test_voila_serves_an_explore_panel(browser, tmp_path):
    pytest.importorskip("voila", reason="needs voila: pip install -r environment.txt")
    port = _free_port()
    args = [
        "voila",
        str(ROOT / "notebooks" / "00_start_here.ipynb"),
        "--no-browser",
        f"--port={port}",
        "--Voila.ip=127.0.0.1",
    ]
    with _server(args, f"http://127.0.0.1:{port}/", tmp_path / "voila.log"):
        page = browser.new_page(viewport={"width": 1000, "height": 800})
        page.goto(f"http://127.0.0.1:{port}/", timeout=120_000)
        page.wait_for_selector(".ccbook-status", timeout=180_000)
        assert page.locator(".ccbook-status").first.inner_text().strip()
        page.close()
