"""The solver's own time of every solve made inside a block of code (``python -m ccbook bench``).

A solve reaches a solver in one of two ways: through ``cvxpy.Problem.solve`` (SCS, a first solve, the MPC
of chapter 4, the inscribed ellipsoids), or through the compiled Clarabel path of
:mod:`ccbook.lmi._compiled` that :meth:`ccbook.lmi._program.LmiProgram.solve` takes for re-solves. Inside
``with solver_clock() as times:`` both append the solver's own time of each solve to ``times``: the first
by wrapping ``cvxpy.Problem.solve`` for the duration of the block (``problem.solver_stats.solve_time``),
the second by :func:`record`. Nothing is changed outside the block, and nothing at import.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["solver_clock", "record"]

#: the lists of the open ``solver_clock`` blocks (empty outside them; changed only by ``solver_clock``)
_OPEN: list[list[float]] = []


def record(seconds: float) -> None:
    """Add the solver's own time of one solve (seconds) to every open :func:`solver_clock`."""
    for times in _OPEN:
        times.append(float(seconds))


@contextmanager
def solver_clock() -> Iterator[list[float]]:
    """Collect the solver's own time (seconds) of every solve inside the ``with`` block.

    Yields a list to which each solve appends its time; solves on other threads (e.g.
    :func:`ccbook.lmi._parallel.beside`) are counted too.
    """
    import cvxpy as cp

    times: list[float] = []
    original = cp.Problem.solve

    def timed(problem, *args, **kwargs):
        try:
            return original(problem, *args, **kwargs)
        finally:
            stats = problem.solver_stats
            times.append(float(stats.solve_time or 0.0) if stats is not None else 0.0)

    cp.Problem.solve = timed
    _OPEN.append(times)
    try:
        yield times
    finally:
        del _OPEN[next(i for i, t in enumerate(_OPEN) if t is times)]
        cp.Problem.solve = original
