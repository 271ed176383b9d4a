"""A real browser: JupyterLab and Voila on 127.0.0.1, driven by Playwright in Debian's headless Chromium.

The test runs a chapter notebook as a student would (Run All), moves the u_max slider of its Explore
panel by typing into the slider's readout, and checks that the status line and the drawn canvas
change; then it asks for an infeasible setting and checks that the message appears and the kernel is
alive. The time from the key press to the changed canvas is printed (a figure, not an assertion).
Without Chromium the test is skipped with the command that installs it.
"""

import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from contextlib import contextmanager
from pathlib import Path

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
    """JupyterLab serving a copy of the notebooks (it saves what it runs; the repository stays clean)."""
    port, token = _free_port(), secrets.token_hex(16)
    served = tmp_path_factory.mktemp("served") / "notebooks"
    shutil.copytree(ROOT / "notebooks", served)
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
        yield f"http://127.0.0.1:{port}", token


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


# In-page watcher: the time from now to the first frame in which the canvas's pixels differ.
WATCH = """sel => {
    const canvas = document.querySelector(sel);
    const before = canvas.toDataURL();
    const start = performance.now();
    window.__ccbookChanged = null;
    const tick = () => {
        if (canvas.toDataURL() !== before) { window.__ccbookChanged = performance.now() - start; }
        else if (performance.now() - start < 30000) { requestAnimationFrame(tick); }
    };
    requestAnimationFrame(tick);
}"""


def _set_readout(page, name, value):
    """Type a value into the number box beside the slider (what a student does for an exact value)."""
    box = page.locator(f".ccbook-control-{name} input").first
    box.scroll_into_view_if_needed()
    box.fill(str(value))
    box.press("Enter")


#: (notebook, (slider, good value, bad value)); served from a copy: JupyterLab saves what it runs
NOTEBOOKS = [("03_ism_linear.ipynb", ("u_max", 5.5, 2.0))]
if (ROOT / "notebooks" / "07_umr_tracking.ipynb").exists():
    NOTEBOOKS.append(("07_umr_tracking.ipynb", ("v_max", None, None)))


@pytest.mark.parametrize(("notebook", "move"), NOTEBOOKS, ids=[name for name, _ in NOTEBOOKS])
def test_slider_redraws_and_infeasible_setting_is_explained(browser, lab, notebook, move, capsys):
    slider, good, bad = move
    base, token = lab
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.goto(f"{base}/lab/tree/{notebook}?reset&token={token}")  # this notebook alone: no restored tabs
    _run_all(page)
    status = page.locator(".ccbook-status").first
    canvas = page.locator(".ccbook-canvas canvas").first
    canvas.scroll_into_view_if_needed()
    text, picture = status.inner_text(), canvas.screenshot()
    current = float(page.locator(f".ccbook-control-{slider} input").first.input_value().replace("−", "-"))
    target = good if good is not None else round(current * 0.8, 3)
    page.evaluate(WATCH, ".ccbook-canvas canvas")
    _set_readout(page, slider, target)
    page.wait_for_function("() => window.__ccbookChanged !== null", timeout=30_000)
    changed = page.evaluate("() => window.__ccbookChanged") / 1e3
    assert canvas.screenshot() != picture
    page.wait_for_function(
        "([sel, old]) => document.querySelector(sel).innerText !== old",
        arg=[".ccbook-status", text],
        timeout=30_000,
    )
    with capsys.disabled():
        ms = 1e3 * changed
        print(f"\n[browser] {notebook}: {slider} → {target}: canvas changed {ms:.0f} ms after the release")
    if bad is not None:
        _set_readout(page, slider, bad)
        page.wait_for_function(
            "sel => /nfeasible|not certified|nvalid/.test(document.querySelector(sel).innerText)",
            arg=".ccbook-status",
            timeout=30_000,
        )
        page.wait_for_selector(IDLE, state="attached", timeout=30_000)
        assert "Dead" not in page.locator(".jp-StatusBar-Item").all_inner_texts().__str__()
    page.close()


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
