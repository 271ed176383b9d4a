"""Sweeps: a grid of designs over two parameters of a case, on any executor.

A sweep answers "where do designs exist?": for every (x, y) of a grid it solves the case's design and
records whether the LMIs were solved and re-checked (``feasible``), whether every hypothesis holds
(``certified``), the volume of the safe set ℰ(R) and the solve time. The grid is cut into rows; each
row is one task that builds the case once and re-solves its compiled problem along the row, so a
process pool (the default) or a ``dask.distributed`` client's executor pays one compile per row.

Results keep the grid's order whatever order the tasks finish in, and a cell whose design raised an
unexpected error is reported in ``errors``, not lost. Each cell is one
:func:`ccbook.studies._feasibility.attempt`.
"""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Mapping
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ccbook._validation import as_count, as_vector, setting_keyword
from ccbook.cases import get_case
from ccbook.core.sets import Ellipsoid
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.studies._feasibility import MAX_CELLS, attempt

__all__ = ["SweepResult", "sweep", "parse_axis", "MAX_CELLS", "MAX_WORKERS"]

#: Largest pool of worker processes a sweep starts (``--workers``).
MAX_WORKERS = 32


@dataclass(frozen=True)
class SweepResult:
    """The outcome of :func:`sweep` on a grid of ``len(ys)`` rows by ``len(xs)`` columns.

    Attributes
    ----------
    case : str
    x_key, y_key : str
        The swept parameters (columns, rows).
    xs, ys : ndarray, shapes (nx,), (ny,)
    feasible, certified : ndarray of bool, shape (ny, nx)
    volume : ndarray, shape (ny, nx)
        Volume of the safe set ℰ(R) of the design (NaN where there is none).
    solve_ms : ndarray, shape (ny, nx)
        Solve time of each design in milliseconds (NaN where the solve raised).
    reasons : tuple of tuple of str
        Per cell: "" for a certified design, else the failed hypotheses or the error.
    errors : dict of (int, int) → str
        Cells whose design raised something other than an infeasibility (row, column → message).
    params : dict
        The other parameters, as used.
    """

    case: str
    x_key: str
    y_key: str
    xs: np.ndarray
    ys: np.ndarray
    feasible: np.ndarray
    certified: np.ndarray
    volume: np.ndarray
    solve_ms: np.ndarray
    reasons: tuple
    errors: dict = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)

    def rows(self) -> list[dict[str, Any]]:
        """One dictionary per cell, row by row (the CSV rows).

        Returns
        -------
        list of dict
        """
        out = []
        for i, y in enumerate(self.ys):
            for j, x in enumerate(self.xs):
                out.append(
                    {
                        self.x_key: float(x),
                        self.y_key: float(y),
                        "feasible": bool(self.feasible[i, j]),
                        "certified": bool(self.certified[i, j]),
                        "volume": _num(self.volume[i, j]),
                        "solve_ms": _num(self.solve_ms[i, j]),
                        "reason": self.reasons[i][j],
                    }
                )
        return out

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`rows` as CSV (empty fields where a number is undefined); returns the path.

        Parameters
        ----------
        path : str or Path
            The file to write (its folder must exist).

        Returns
        -------
        Path
        """
        path = Path(path)
        rows = self.rows()
        with path.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows({k: ("" if v is None else v) for k, v in row.items()} for row in rows)
        return path


def _num(value: float) -> float | None:
    return None if not math.isfinite(value) else float(value)


def parse_axis(text: str, name: str = "axis") -> tuple[str, np.ndarray]:
    """Parse ``KEY=LO:HI:N`` into the key and ``N`` evenly spaced values from LO to HI.

    ``name`` is what an error calls the axis (``--x`` on the command line).

    Examples
    --------
    >>> key, values = parse_axis("u_max=1:3:3")
    >>> key, values.tolist()
    ('u_max', [1.0, 2.0, 3.0])
    """
    key, sep, spec = str(text).partition("=")
    parts = spec.split(":")
    if not sep or not key or len(parts) != 3:
        raise InvalidInput(name, text, "must be KEY=LO:HI:N, e.g. u_max=1:5:9")
    try:
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise InvalidInput(name, text, "LO and HI must be numbers and N an integer") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or n < 1 or (n > 1 and hi <= lo):
        raise InvalidInput(name, text, "needs finite LO < HI and N ≥ 1")
    if n > MAX_CELLS:
        raise InvalidInput(name, text, f"N must be at most {MAX_CELLS} (the cells of a whole grid)")
    return key.strip(), np.linspace(lo, hi, n)


def _axis(case, name: str, axis) -> tuple[str, np.ndarray]:
    """An axis of :func:`sweep`: ``(KEY, values)`` with at least one value, or the text ``KEY=LO:HI:N``."""
    if isinstance(axis, str):
        key, values = parse_axis(axis, name)
    elif isinstance(axis, tuple | list) and len(axis) == 2 and isinstance(axis[0], str):
        key, values = axis[0].strip(), as_vector(f"{name} values", axis[1])
    else:
        raise InvalidInput(
            name, axis, "must be (KEY, values) or the text 'KEY=LO:HI:N', e.g. ('u_max', [1, 2])"
        )
    case.param(key)  # an unknown key lists the case's parameters
    if values.size == 0:
        raise InvalidInput(f"{name} values", axis[1], "must hold at least one value")
    return key, values


def _check_grid(case, base: dict, x: tuple[str, np.ndarray], y: tuple[str, np.ndarray]) -> None:
    """Parse the other values alone, every value of each axis (at the other's first), then the corners."""
    (x_key, xs), (y_key, ys) = x, y
    case.parse(base)
    for value in xs:
        case.parse({**base, x_key: value, y_key: ys[0]})
    for value in ys:
        case.parse({**base, x_key: xs[0], y_key: value})
    for value in (xs[0], xs[-1]):
        for other in (ys[0], ys[-1]):
            case.parse({**base, x_key: value, y_key: other})


def _cell(case, setting: dict, form: str | None) -> dict:
    """One cell of the grid: the design's verdict, the volume of ℰ(R), the solve time, or the reason."""
    cell = {"feasible": False, "certified": False, "volume": math.nan, "solve_ms": math.nan}
    start = time.perf_counter()
    design, error = attempt(case, setting, form=form)
    if isinstance(error, InfeasibleDesign):
        cell["reason"] = f"infeasible: {error.reason}"
    elif error is not None:
        cell["reason"], cell["error"] = f"error: {error}", str(error)
    else:
        cell["solve_ms"] = 1e3 * (time.perf_counter() - start)
        cell["feasible"], cell["certified"] = design.feasible, design.certified
        if "R" in design.matrices:
            cell["volume"] = Ellipsoid(design.matrices["R"]).volume()
        cell["reason"] = "" if design.certified else "not certified: " + ", ".join(design.failures())
    return cell


def _row(case_name: str, setting: dict, form: str | None, x: tuple[str, list], y: tuple[str, float]):
    """Solve one row of the grid, ``x`` = (name, values) at ``y`` = (name, value), in a worker."""
    case = get_case(case_name)
    (x_key, xs), (y_key, y) = x, y
    return [_cell(case, {**setting, x_key: x, y_key: y}, form) for x in xs]


@setting_keyword
def sweep(
    case: str,
    x: tuple[str, Any],
    y: tuple[str, Any],
    *,
    setting: Mapping[str, Any] | None = None,
    form: str | None = None,
    executor: Executor | None = None,
    workers: int = 2,
    progress: bool = False,
) -> SweepResult:
    """Solve a case's design on a grid over two parameters.

    Parameters
    ----------
    case : str
        A case name (see ``python -m ccbook cases``).
    x, y : (str, array_like) or str
        Parameter name and values of the columns and of the rows (at least one value each), or the
        text ``KEY=LO:HI:N`` (:func:`parse_axis`).
    setting : mapping, optional
        Values of the other parameters (defaults otherwise; ``params`` is the keyword's old name,
        deprecated).
    form : str, optional
        The LMI form (the case's default when omitted).
    executor : concurrent.futures.Executor, optional
        Where the rows run; e.g. ``dask.distributed.Client(...).get_executor()`` for a cluster. When
        omitted, a ``ProcessPoolExecutor(workers)`` is made for this call and shut down after it.
    workers : int
        Size of that default pool, 1 to :data:`MAX_WORKERS` (no more processes than rows are started).
    progress : bool
        Show a progress bar (tqdm) over the rows.

    Returns
    -------
    SweepResult

    Notes
    -----
    Every value of each axis is validated by the case (``Case.parse``, with the other axis's first
    value, and the four corners) before any solve, so a bad axis fails at once with ``InvalidInput``;
    the grid size is bounded by :data:`MAX_CELLS`.
    """
    template = get_case(case)
    workers = as_count("workers", workers, 1, MAX_WORKERS)
    (x_key, xs), (y_key, ys) = _axis(template, "x", x), _axis(template, "y", y)
    if x_key == y_key:
        raise InvalidInput("y", y_key, "must differ from the x parameter")
    if xs.size * ys.size > MAX_CELLS:
        raise InvalidInput("grid", f"{ys.size}×{xs.size}", f"must have at most {MAX_CELLS} cells")
    base = dict(setting or {})
    _check_grid(template, base, (x_key, xs), (y_key, ys))
    template.check_form(form)
    own = executor is None
    pool = ProcessPoolExecutor(max_workers=min(workers, ys.size)) if own else executor
    try:
        futures = [pool.submit(_row, case, base, form, (x_key, xs.tolist()), (y_key, float(yv))) for yv in ys]
        rows = []
        bar = _bar(len(futures), f"sweep {case}") if progress else None
        for future in futures:
            rows.append(future.result())
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
    finally:
        if own:
            pool.shutdown()
    grid = {
        k: np.array([[c[k] for c in row] for row in rows])
        for k in ("feasible", "certified", "volume", "solve_ms")
    }
    errors = {(i, j): c["error"] for i, row in enumerate(rows) for j, c in enumerate(row) if "error" in c}
    return SweepResult(
        case=template.name,
        x_key=x_key,
        y_key=y_key,
        xs=xs,
        ys=ys,
        feasible=grid["feasible"].astype(bool),
        certified=grid["certified"].astype(bool),
        volume=grid["volume"].astype(float),
        solve_ms=grid["solve_ms"].astype(float),
        reasons=tuple(tuple(c["reason"] for c in row) for row in rows),
        errors=errors,
        params=template.parse(base),
    )


def _bar(total: int, desc: str):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, leave=False)
