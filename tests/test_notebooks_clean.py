"""Notebooks are stored without outputs, with unique cell ids and with short code cells.

The project's standard: cells are short, each doing one step, with the derivation in Markdown beside it.
A code cell has at most ``SHORT`` lines in the notebooks listed in ``STRICT``. The others (06–08, being
edited by the robot engineers) keep the old limit ``LONG`` until they are split, and so do nbgrader answer
cells: an answer is one student's search, and the course tool keeps its id, metadata and shape.
"""

import json
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).parent.parent / "notebooks").glob("*.ipynb"))
SHORT, LONG = 15, 40
STRICT = {
    "00_start_here",
    "02_preliminaries",
    "03_ism_linear",
    "04_interval_predictor_mpc",
    "05_event_triggered",
    "A_thesis_vs_workbook",
}


def _lines(cell) -> int:
    return len("".join(cell["source"]).splitlines())


def _limit(path: Path, cell) -> int:
    answer = cell.get("metadata", {}).get("nbgrader", {}).get("solution", False)
    return SHORT if path.stem in STRICT and not answer else LONG


def test_there_are_notebooks():
    names = {p.stem for p in NOTEBOOKS}
    assert {"00_start_here", "02_preliminaries"} <= names
    assert STRICT <= names, STRICT - names


def test_the_limit_can_fail():
    long_cell = {"cell_type": "code", "source": ["x = 1\n"] * (SHORT + 1), "metadata": {}}
    assert _lines(long_cell) > _limit(Path("03_ism_linear.ipynb"), long_cell)
    answer = dict(long_cell, metadata={"nbgrader": {"solution": True}})
    assert _lines(answer) <= _limit(Path("03_ism_linear.ipynb"), answer) == LONG


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_has_no_outputs_unique_ids_and_short_cells(path):
    nb = json.loads(path.read_text())
    ids = [cell.get("id") for cell in nb["cells"]]
    assert None not in ids and len(ids) == len(set(ids)), f"{path.name}: missing or repeated cell ids"
    long_cells = []
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            assert not cell.get("outputs"), f"{path.name} is stored with outputs"
            assert cell.get("execution_count") is None, f"{path.name} has execution counts"
            if _lines(cell) > _limit(path, cell):
                long_cells.append((cell["id"], _lines(cell)))
    assert not long_cells, f"{path.name}: code cells over {_limit(path, {})} lines (id, lines): {long_cells}"
