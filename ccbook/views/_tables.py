r"""Markdown tables that render: cells split as JupyterLab splits them, and ``|`` in cell text escaped.

JupyterLab renders GitHub-flavoured Markdown: a ``|`` in a cell's text starts a new cell unless it is
written ``\|``. It takes ``$…$`` and ``$$…$$`` maths out before it renders, so a ``|`` inside maths is
safe (and must stay unescaped: ``\|`` is ‖ in LaTeX).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

__all__ = ["markdown_table", "table_cells", "markdown_tables"]

_DELIMITER = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
_MATH = re.compile(r"\$\$.+?\$\$|\$[^$]+\$")
_BARE_PIPE = re.compile(r"(?<!\\)\|")


def table_cells(row: str) -> list[str]:
    r"""The cells of one table row, split as a GFM renderer splits it (maths kept whole).

    Examples
    --------
    >>> len(table_cells("| |x| ≤ 1 | b |")), len(table_cells(r"| \|x\| ≤ 1 | $|y|$ |"))
    (4, 2)
    """
    text = _MATH.sub("M", row.strip()).replace("\\|", "")
    text = text[1:] if text.startswith("|") else text
    text = text[:-1] if text.endswith("|") else text
    return text.split("|")


def markdown_tables(source: str) -> list[tuple[str, list[str]]]:
    """``(header, rows)`` of every table in a Markdown text, outside fenced code blocks."""
    lines, fenced, out, i = source.splitlines(), False, [], 0
    while i < len(lines):
        line = lines[i].strip()
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and "|" in line and i + 1 < len(lines) and _DELIMITER.match(lines[i + 1].strip()):
            j = i + 2
            while j < len(lines) and lines[j].strip() and "|" in lines[j]:
                j += 1
            out.append((line, lines[i + 2 : j]))
            i = j
            continue
        i += 1
    return out


def _escape(cell) -> str:
    r"""``|`` outside maths written ``\|``; newlines as spaces."""
    text = str(cell).replace("\n", " ")
    parts, last = [], 0
    for m in _MATH.finditer(text):
        parts.append(_BARE_PIPE.sub(r"\\|", text[last : m.start()]) + m.group(0))
        last = m.end()
    return "".join(parts) + _BARE_PIPE.sub(r"\\|", text[last:])


def markdown_table(header: Sequence, rows: Iterable[Sequence]) -> str:
    r"""A GFM table (text for ``IPython.display.Markdown``), its cells escaped, its rows checked.

    Parameters
    ----------
    header : sequence
        The column titles.
    rows : iterable of sequences
        The cells, as many per row as the header (any value; shown with ``str``).

    Returns
    -------
    str
        The table's Markdown.

    Raises
    ------
    ValueError
        If a row has another number of cells than the header (before or after escaping).

    Examples
    --------
    >>> print(markdown_table(["check", "value"], [("|û| ≤ u_max", 1)]))
    | check | value |
    |---|---|
    | \|û\| ≤ u_max | 1 |
    """
    rows = [list(r) for r in rows]
    for r in rows:
        if len(r) != len(header):
            raise ValueError(f"row {r!r} has {len(r)} cells, the header {len(header)}")
    lines = ["| " + " | ".join(_escape(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_escape(c) for c in r) + " |" for r in rows]
    for line in lines[2:]:
        if len(table_cells(line)) != len(header):
            raise ValueError(f"row {line!r} does not render with {len(header)} cells")
    return "\n".join(lines)
