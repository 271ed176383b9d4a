"""Where designs exist over two parameters: the grid evaluation and its small HTML map.

:func:`feasibility_grid` is one small function of (case, setting, two parameter ranges). It is also the
grid of :func:`ccbook.studies._feasibility.feasibility_grid`, the search over a case's settings that
exercises and notebooks call: the panel sits below the cases and cannot import that wing, so the wing
calls the panel's grid, and both colour every cell the same way.
"""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from ccbook.errors import CcbookError
from ccbook.views._status import STATES, number

__all__ = ["INFEASIBLE", "NOT_CERTIFIED", "CERTIFIED", "FILL", "feasibility_grid", "map_html", "nearest"]

INFEASIBLE, NOT_CERTIFIED, CERTIFIED = 0, 1, 2
FILL = {INFEASIBLE: "#f4a6a6", NOT_CERTIFIED: "#f3dd8c", CERTIFIED: "#b7e1a1"}


def feasibility_grid(
    case,
    setting: Mapping[str, Any],
    x: str,
    x_values: Sequence[float],
    y: str,
    y_values: Sequence[float],
    *,
    progress: Callable[[int, int], None] | None = None,
) -> np.ndarray:
    """The design state at every (y, x) of a grid, the other parameters at ``setting``.

    Parameters
    ----------
    case : ccbook.cases.Case
        Anything with ``parse(values)`` and ``design(setting)``.
    setting : mapping
        The setting (parsed values of every parameter).
    x, y : str
        Parameter names of the columns and rows.
    x_values, y_values : sequence of float
    progress : callable, optional
        Called as ``progress(done, total)`` after each design.

    Returns
    -------
    ndarray of int, shape (len(y_values), len(x_values))
        :data:`CERTIFIED`, :data:`NOT_CERTIFIED` or :data:`INFEASIBLE` (no design, or the value is
        not admissible).
    """
    grid = np.zeros((len(y_values), len(x_values)), int)
    total, done = grid.size, 0
    for i, yv in enumerate(y_values):
        for j, xv in enumerate(x_values):
            try:
                design = case.design(case.parse(dict(setting, **{x: float(xv), y: float(yv)})))
                grid[i, j] = CERTIFIED if design.certified else NOT_CERTIFIED
            except CcbookError:
                grid[i, j] = INFEASIBLE
            done += 1
            if progress is not None:
                progress(done, total)
    return grid


def nearest(values: Sequence[float], value: float) -> int:
    """Index of the grid value nearest to ``value``."""
    return int(np.argmin(np.abs(np.asarray(values, float) - float(value))))


def map_html(grid: np.ndarray, x: str, x_values, y: str, y_values, current: Mapping[str, Any]) -> str:
    """The grid as a small coloured HTML table (rows: y from the top down), ★ nearest to ``current``."""
    star = (nearest(y_values, current[y]), nearest(x_values, current[x]))
    head = "".join(f"<th style='font-weight:normal'>{number(v, 3)}</th>" for v in x_values)
    rows = []
    for i in range(len(y_values) - 1, -1, -1):
        cells = "".join(
            f"<td style='background:{FILL[int(grid[i, j])]};width:2.2em;text-align:center'>"
            f"{'★' if (i, j) == star else ''}</td>"
            for j in range(len(x_values))
        )
        rows.append(f"<tr><th style='font-weight:normal'>{number(y_values[i], 3)}</th>{cells}</tr>")
    legend = ", ".join(
        f"<span style='background:{FILL[k]}'>&nbsp;{STATES[s][0].lower()}&nbsp;</span>"
        for k, s in ((CERTIFIED, "certified"), (NOT_CERTIFIED, "not certified"), (INFEASIBLE, "infeasible"))
    )
    return (
        f"<div style='font-size:85%'>Designs over {html.escape(y)} (rows) × {html.escape(x)} (columns): "
        f"{legend}; ★ nearest to the current setting."
        f"<table><tr><th>{html.escape(y)} \\ {html.escape(x)}</th>{head}</tr>{''.join(rows)}</table></div>"
    )
