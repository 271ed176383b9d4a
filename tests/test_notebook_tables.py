"""Every Markdown table of every notebook renders: each row has as many cells as its header.

A ``|`` inside a cell's text splits the cell (GitHub-flavoured Markdown, as JupyterLab renders it)
unless it is escaped as ``\\|``. JupyterLab takes ``$…$`` and ``$$…$$`` maths out before it renders
the Markdown, so a ``|`` inside maths is safe (and must not be escaped: ``\\|`` is ‖ in LaTeX).
"""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).parent.parent / "notebooks").glob("*.ipynb"))
_DELIMITER = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
_MATH = re.compile(r"\$\$.+?\$\$|\$[^$]+\$")


def cells(row: str) -> list[str]:
    """The cells of one table row, as a GFM renderer splits it."""
    text = _MATH.sub("M", row.strip()).replace("\\|", "")
    if text.startswith("|"):
        text = text[1:]
    if text.endswith("|"):
        text = text[:-1]
    return text.split("|")


def tables(source: str):
    """(header, rows) of every table in a Markdown text, outside fenced code blocks."""
    lines, fenced, out = source.splitlines(), False, []
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and "|" in line and i + 1 < len(lines) and _DELIMITER.match(lines[i + 1].strip()):
            rows, j = [], i + 2
            while j < len(lines) and lines[j].strip() and "|" in lines[j]:
                rows.append(lines[j])
                j += 1
            out.append((line, rows))
            i = j
            continue
        i += 1
    return out


def test_the_splitter_follows_gfm():
    assert len(cells("| a | b |")) == 2
    assert len(cells("| `\\|S1 δ\\|` | b |")) == 2
    assert len(cells("| $|x| \\le 1$ | b |")) == 2
    assert len(cells("| |x| ≤ 1 | b |")) == 4
    assert len(tables("| a | b |\n| --- | --- |\n| 1 | 2 |\n\ntext")[0][1]) == 1
    assert tables("```\n| a |\n| --- |\n```") == []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_table_row_has_the_headers_cells(path):
    nb = json.loads(path.read_text())
    bad = []
    for k, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "markdown":
            continue
        source = "".join(cell["source"])
        for header, rows in tables(source):
            width = len(cells(header))
            bad += [(cell.get("id", k), row) for row in rows if len(cells(row)) != width]
    assert not bad, bad
