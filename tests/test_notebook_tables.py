r"""Every Markdown table of every notebook renders: each row has as many cells as its header.

That covers the tables a code cell displays: one built from values at run time goes through
``ccbook.markdown_table`` (which escapes ``|`` in the cells' text and checks every row when the notebook
runs); only tables typed out as literal text may be written by hand, and those are checked here.

A ``|`` inside a cell's text splits the cell (GitHub-flavoured Markdown, as JupyterLab renders it)
unless it is escaped as ``\|``. JupyterLab takes ``$…$`` and ``$$…$$`` maths out before it renders
the Markdown, so a ``|`` inside maths is safe (and must not be escaped: ``\|`` is ‖ in LaTeX).
"""

import json
import re
from pathlib import Path

import pytest

from ccbook.views._tables import markdown_table, markdown_tables, table_cells

NOTEBOOKS = sorted((Path(__file__).parent.parent / "notebooks").glob("*.ipynb"))
cells, tables = table_cells, markdown_tables


def test_the_splitter_follows_gfm():
    assert len(cells("| a | b |")) == 2
    assert len(cells("| `\\|S1 δ\\|` | b |")) == 2
    assert len(cells("| $|x| \\le 1$ | b |")) == 2
    assert len(cells("| |x| ≤ 1 | b |")) == 4
    assert len(tables("| a | b |\n| --- | --- |\n| 1 | 2 |\n\ntext")[0][1]) == 1
    assert tables("```\n| a |\n| --- |\n```") == []


def test_markdown_table_escapes_pipes_outside_maths():
    text = markdown_table(["a", "b"], [("|S1 δ_k|", "$|x| \\le 1$"), (1, 2)])
    ((header, rows),) = tables(text)
    assert [len(cells(r)) for r in rows] == [2, 2] and "\\|S1 δ_k\\|" in text and "$|x| \\le 1$" in text
    with pytest.raises(ValueError, match="cells"):
        markdown_table(["a", "b"], [(1, 2, 3)])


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


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_tables_written_out_in_code_cells_render(path):
    """Tables typed as triple-quoted text in code cells (``Markdown(f'''…''')``); tables built from rows
    at run time go through ``ccbook.markdown_table``, which checks them when the notebook runs."""
    nb = json.loads(path.read_text())
    bad = []
    for k, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "code":
            continue
        for literal in re.findall(r"(?s)'''(.*?)'''|\"\"\"(.*?)\"\"\"", "".join(cell["source"])):
            for header, rows in tables("".join(literal)):
                width = len(cells(header))
                bad += [(cell.get("id", k), row) for row in rows if len(cells(row)) != width]
    assert not bad, bad


_LITERAL = re.compile(r"(?s)'\'\'.*?'\'\'|\"\"\".*?\"\"\"")
_DELIMITER_TEXT = re.compile(r"\|\s*:?-{3,}")


def _hand_built_tables(source: str) -> bool:
    """A table delimiter row written in code outside a triple-quoted literal: a table joined by hand."""
    return bool(_DELIMITER_TEXT.search(_LITERAL.sub("", source)))


def test_hand_built_tables_are_found():
    assert _hand_built_tables('Markdown("| a | b |\\n|---|---|\\n" + rows)')
    assert not _hand_built_tables("Markdown(markdown_table(['a', 'b'], rows))")
    assert not _hand_built_tables('Markdown("""\n| a |\n|---|\n| 1 |\n""")')


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_tables_built_at_run_time_go_through_markdown_table(path):
    """A row joined by hand (``f"| {name} | ..."``) breaks when a value holds ``|`` (``max |G0 z|``)."""
    nb = json.loads(path.read_text())
    bad = [
        cell.get("id", k)
        for k, cell in enumerate(nb["cells"])
        if cell["cell_type"] == "code" and _hand_built_tables("".join(cell["source"]))
    ]
    assert not bad, (
        f"{path.name}: tables joined by hand in cells {bad}; build them with ccbook.markdown_table"
    )
