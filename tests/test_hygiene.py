"""Import hygiene: light imports and no global state written at import."""

import json
import subprocess
import sys

HEAVY = """
import sys, json
import {module}
print(json.dumps([m for m in ("matplotlib", "cvxpy", "ipywidgets", "control") if m in sys.modules]))
"""

# Third-party libraries (scipy among them) add warning filters when imported; load them first so
# that what is compared afterwards is what ccbook's own modules do at import.
STATE = """
import importlib, json, warnings
import numpy as np, scipy.optimize, scipy.spatial, scipy.linalg, cvxpy, matplotlib, control
import ipywidgets
def state():
    return (np.get_printoptions(), list(warnings.filters), dict(matplotlib.rcParams))
report = {{}}
for name in {module}:
    before = state()
    importlib.import_module(name)
    report[name] = [a == b for a, b in zip(before, state())]
print(json.dumps(report))
"""


def _probe(template, module):
    out = subprocess.run(
        [sys.executable, "-c", template.format(module=module)],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return json.loads(out.stdout)


def test_import_sets_loads_neither_matplotlib_cvxpy_nor_ipywidgets():
    assert _probe(HEAVY, "ccbook.core.sets") == []


def test_import_ccbook_loads_nothing_heavy():
    assert _probe(HEAVY, "ccbook") == []


def test_only_widgets_imports_ipywidgets():
    for module in ("ccbook.cases", "ccbook.cli", "ccbook.views.plotting", "ccbook.methods._saturation"):
        assert "ipywidgets" not in _probe(HEAVY, module), module


def test_no_module_writes_printoptions_filters_or_rcparams_at_import():
    modules = [
        "ccbook.lmi._program",
        "ccbook.methods._saturation",
        "ccbook.sim._engine",
        "ccbook.views.plotting",
        "ccbook.cases",
        "ccbook.views._panel",
        "ccbook.cli",
        "ccbook.studies._bench",
    ]
    report = _probe(STATE, repr(modules))
    assert report == {name: [True, True, True] for name in modules}
