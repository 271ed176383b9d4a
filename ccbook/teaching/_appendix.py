"""Helpers of the appendix notebook ``A_thesis_vs_workbook``: printed beside computed, and links.

The appendix puts every printed number of the thesis (:mod:`ccbook.thesis`) beside the value the
workbook computes, with the checks each passes or fails and a link to the chapter notebook's section
that shows it. These helpers only format and compare; every number comes from the cases and methods.

Examples
--------
>>> from ccbook import comparison_rows, fmt, heading_link
>>> fmt([[1.0, 0.5], [0.5, 2.0]], digits=2)
'[[1, 0.5], [0.5, 2]]'
>>> heading_link("03_ism_linear", "Thesis beside workbook")
'[03, Thesis beside workbook](03_ism_linear.ipynb#Thesis-beside-workbook)'
>>> comparison_rows([("γ", 50.0, 50.0)])
[('γ', '50', '50', '0')]
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from ccbook.errors import InvalidInput

__all__ = ["fmt", "heading_link", "max_gap", "comparison_rows", "notebook_anchors", "missing_anchors"]

_LINK = re.compile(r"\]\(([^)#\s]+\.ipynb)#([^\s]+)\)$")


def fmt(value, digits: int = 4) -> str:
    """A number, vector or matrix on one line with ``digits`` significant digits.

    Parameters
    ----------
    value : float or array_like
        Scalar, shape (n,) or shape (m, n).
    digits : int
        Significant digits (1 to 12).

    Returns
    -------
    str
        ``'1.5'``, ``'[1, 2]'`` or ``'[[1, 2], [3, 4]]'``.
    """
    if not (isinstance(digits, int) and 1 <= digits <= 12):
        raise InvalidInput("digits", digits, "an integer from 1 to 12")
    arr = np.asarray(value, dtype=float)

    def one(x: float) -> str:
        return f"{x:.{digits}g}"

    if arr.ndim == 0:
        return one(float(arr))
    if arr.ndim == 1:
        return "[" + ", ".join(one(x) for x in arr) + "]"
    if arr.ndim == 2:
        return "[" + ", ".join("[" + ", ".join(one(x) for x in row) + "]" for row in arr) + "]"
    raise InvalidInput("value", arr.shape, "a scalar, a vector or a matrix")


def heading_link(notebook: str, heading: str, label: str | None = None) -> str:
    """A relative Markdown link to a Markdown heading of a chapter notebook (JupyterLab anchors).

    JupyterLab gives each heading the anchor ``#`` + its text with spaces replaced by ``-``.
    ``label`` defaults to the notebook's number and the heading.

    Parameters
    ----------
    notebook : str
        The notebook's name in notebooks/, without ``.ipynb``.
    heading : str
        The text of one of its Markdown headings (without ``|``).
    label : str, optional
        The link's text.

    Returns
    -------
    str
        ``[label](notebook.ipynb#anchor)``.

    Raises
    ------
    InvalidInput
        For a path or a ``.ipynb`` name, or an empty heading.
    """
    if not notebook or "/" in notebook or notebook.endswith(".ipynb"):
        raise InvalidInput("notebook", notebook, "a notebook name in notebooks/ without '.ipynb'")
    if not heading.strip() or "|" in heading:
        raise InvalidInput("heading", heading, "the text of a Markdown heading, without '|'")
    text = label if label is not None else f"{notebook.split('_')[0]}, {heading}"
    return f"[{text}]({notebook}.ipynb#{heading.strip().replace(' ', '-')})"


def max_gap(printed, computed) -> float:
    """Largest absolute entrywise difference between a printed and a computed number or matrix.

    Parameters
    ----------
    printed, computed : float or array_like
        The thesis's number and the workbook's, of the same shape.

    Returns
    -------
    float
        max |printed − computed| (0 for empty arrays).

    Raises
    ------
    InvalidInput
        If the shapes differ (a printed matrix compared with something else).
    """
    a, b = np.asarray(printed, dtype=float), np.asarray(computed, dtype=float)
    if a.shape != b.shape:
        raise InvalidInput("computed", b.shape, f"the printed shape {a.shape}")
    return float(np.max(np.abs(a - b))) if a.size else 0.0


def comparison_rows(items: Iterable[tuple], digits: int = 4) -> list[tuple[str, str, str, str]]:
    """Rows ``(name, printed, workbook, largest difference)`` for :func:`ccbook.markdown_table`.

    ``items`` are ``(name, printed, computed)``; a ``None`` or text entry is shown as given and its
    difference as ``—``.

    Parameters
    ----------
    items : iterable of (name, printed, computed)
        Numbers or arrays (or ``None`` or text).
    digits : int
        Significant digits shown (:func:`fmt`).

    Returns
    -------
    list of (str, str, str, str)
    """
    rows = []
    for name, printed, computed in items:
        numeric = all(x is not None and not isinstance(x, str) for x in (printed, computed))
        gap = fmt(max_gap(printed, computed), 2) if numeric else "—"
        show = [
            x if isinstance(x, str) else ("—" if x is None else fmt(x, digits)) for x in (printed, computed)
        ]
        rows.append((str(name), show[0], show[1], gap))
    return rows


def notebook_anchors(path) -> set[str]:
    """The heading anchors of a notebook's Markdown cells (text with spaces replaced by ``-``)."""
    cells = json.loads(Path(path).read_text(encoding="utf-8"))["cells"]
    out = set()
    for cell in cells:
        if cell["cell_type"] == "markdown":
            for line in "".join(cell["source"]).splitlines():
                if line.startswith("#"):
                    out.add(line.lstrip("#").strip().replace(" ", "-"))
    return out


def missing_anchors(links: Iterable[str], folder) -> list[str]:
    """The links of :func:`heading_link` whose notebook (in ``folder``) or heading does not exist.

    Parameters
    ----------
    links : iterable of str
        Markdown links made by :func:`heading_link`.
    folder : path-like
        The notebooks' folder.

    Returns
    -------
    list of str
        The broken links (also those that are not links of :func:`heading_link`).
    """
    missing, cache = [], {}
    for link in links:
        m = _LINK.search(link)
        if m is None:
            missing.append(link)
            continue
        path = Path(folder) / m.group(1)
        if path not in cache:
            cache[path] = notebook_anchors(path) if path.is_file() else set()
        if m.group(2) not in cache[path]:
            missing.append(link)
    return missing
