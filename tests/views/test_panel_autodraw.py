"""Under ``%matplotlib widget`` a move sends the browser its status line, then one picture, and nothing else.

pyplot's auto-draw (the figure's stale callback, active in interactive mode) used to send the browser a
"draw" event for every artist a render moved, hundreds per move, before the status line: each asks the
browser to request a whole redraw from the kernel. The panel draws once, when everything has moved. The
check runs in a fresh interpreter, since it selects ipympl's backend and interactive mode.
"""

import json
import os
import subprocess
import sys
from importlib.util import find_spec
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = """
import json
import matplotlib
matplotlib.use("module://ipympl.backend_nbagg")
import matplotlib.pyplot as plt
plt.ion()  # what %matplotlib widget does
from ccbook.cases import explore_case

panel = explore_case("saturation-demo")
canvas, events = panel.fig.canvas, []
canvas.syncing_data_url = False  # as once a browser has shown the canvas
send_event, send_binary = canvas.send_event, canvas.send_binary
canvas.send_event = lambda name, **kw: (events.append(name), send_event(name, **kw))[1]
canvas.send_binary = lambda data: (events.append("picture"), send_binary(data))[1]
panel.status.observe(lambda change: events.append("status"), "value")
panel.controls["u_max"].value = 1.5
print(json.dumps([panel.interactive, events]))
"""


@pytest.mark.skipif(find_spec("ipympl") is None, reason="needs ipympl (the notebook extra)")
def test_a_move_sends_the_status_line_then_one_picture():
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=300, check=True
    )
    interactive, events = json.loads(done.stdout.strip().splitlines()[-1])
    assert interactive and events == ["status", "picture"]
