"""Notebooks are stored without outputs and with short cells."""

import json
from pathlib import Path

NOTEBOOKS = sorted((Path(__file__).parent.parent / "notebooks").glob("*.ipynb"))


def test_there_are_notebooks():
    names = {p.stem for p in NOTEBOOKS}
    assert {"00_start_here", "02_preliminaries"} <= names


def test_notebooks_have_no_outputs_and_short_cells():
    for path in NOTEBOOKS:
        nb = json.loads(path.read_text())
        for cell in nb["cells"]:
            if cell["cell_type"] == "code":
                assert not cell.get("outputs"), f"{path.name} is stored with outputs"
                assert cell.get("execution_count") is None, f"{path.name} has execution counts"
                assert len("".join(cell["source"]).splitlines()) <= 40, f"{path.name}: a code cell is long"
