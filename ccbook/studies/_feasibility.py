"""Search over a case's settings: a design here, the designs over a grid, the largest value with one.

The one place for "has this setting of a case a (certified) design?" and the searches built on it:
:func:`attempt` and :func:`design_at` (the design, or why there is none), :func:`certified_at` (the
verdict), :func:`feasibility_grid` (the state over two parameters), :func:`largest` and :func:`smallest`
(a bisection on one parameter, its solves bounded before the first). A setting the case does not admit
has "no design"; ``retries`` re-solves after an inaccurate solver status (the floats nudged by 1e-9).

The Explore panel sits below the cases and cannot import this wing: its map,
:func:`ccbook.views._feasibility.feasibility_grid`, is the grid :func:`feasibility_grid` computes, so the
panel and a notebook colour every cell the same way. A method's own search (Algorithm 5.2,
:func:`ccbook.methods.sampled._krasovskii.largest_feasible`) belongs to the method; here only the setting
of a case moves.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any, NamedTuple

import numpy as np

from ccbook._validation import as_positive, as_scalar, as_vector
from ccbook.errors import CcbookError, InfeasibleDesign, InvalidInput
from ccbook.limits import bisection_budget
from ccbook.views._feasibility import CERTIFIED, INFEASIBLE, NOT_CERTIFIED
from ccbook.views._feasibility import feasibility_grid as _state_grid

__all__ = ["MAX_CELLS", "NEEDS", "attempt", "design_at", "certified_at", "feasibility_grid", "largest"]
__all__ += ["smallest", "CERTIFIED", "NOT_CERTIFIED", "INFEASIBLE"]

#: the largest grid (rows × columns) that :func:`feasibility_grid` and ``sweep`` accept, checked first
MAX_CELLS = 10_000
#: what a search asks of a design: every hypothesis holds, or only the LMIs solved and re-checked
NEEDS = ("certified", "feasible")


def _case(case):
    """``case`` itself, or the case of that name."""
    from ccbook.cases import get_case

    return get_case(case) if isinstance(case, str) else case


def attempt(case, setting: Mapping[str, Any], *, form: str | None = None, retries: int = 0):
    """The design of ``case`` at ``setting``, or the ccbook error that says why there is none.

    Parameters
    ----------
    case : ccbook.cases.Case or str
        A case (anything with ``name``, ``parse(values)`` and ``design(setting, form=None)``) or its name.
    setting : mapping
        Values of the case's parameters (raw or parsed; the others keep their defaults).
    form : str, optional
        The LMI form (the case's default when omitted).
    retries : int
        How often a solve that stopped at an inaccurate status is re-tried, every float of the setting
        nudged by a relative 1e-9 each time (0: never).

    Returns
    -------
    (Design or None, CcbookError or None)
        The design and None, or None and the error (``InfeasibleDesign``, or ``InvalidInput`` ...).
    """
    case, values = _case(case), dict(setting)
    for _ in range(retries):
        design, error = _solve(case, values, form)
        if not _inaccurate(error):
            return design, error
        values = {k: (v * (1 + 1e-9) if isinstance(v, float) else v) for k, v in values.items()}
    return _solve(case, values, form)


def _solve(case, values: Mapping[str, Any], form: str | None):
    try:
        return case.design(case.parse(values), form=form), None
    except CcbookError as exc:
        return None, exc


def _inaccurate(error: CcbookError | None) -> bool:
    """Whether ``error`` is a solve that stopped at an inaccurate status (worth a nudged re-try)."""
    return isinstance(error, InfeasibleDesign) and "inaccurate" in str(getattr(error, "status", ""))


def design_at(case, setting: Mapping[str, Any], *, form: str | None = None, retries: int = 0):
    """The design of ``case`` at ``setting``, or None when there is none.

    Parameters
    ----------
    case, setting, form, retries
        As for :func:`attempt`.

    Returns
    -------
    ccbook.lmi._record.Design or None
    """
    return attempt(case, setting, form=form, retries=retries)[0]


def _check_need(need: str) -> str:
    if need not in NEEDS:
        raise InvalidInput("need", need, "must be 'certified' or 'feasible'")
    return need


def certified_at(
    case, setting: Mapping[str, Any], *, need: str = "certified", form: str | None = None, retries: int = 0
) -> bool:
    """Whether ``case`` has a design at ``setting`` that is certified (or, ``need="feasible"``, feasible).

    Parameters
    ----------
    case, setting, form, retries
        As for :func:`attempt`.
    need : {"certified", "feasible"}
        Every hypothesis of the theorem holds, or only the LMIs were solved and re-checked.

    Returns
    -------
    bool
        False when there is no design (or the setting is not admissible).

    Examples
    --------
    >>> certified_at("saturation-demo", {"u_max": 1.0}), certified_at("saturation-demo", {"u_max": 0.01})
    (True, False)
    """
    _check_need(need)
    design = design_at(case, setting, form=form, retries=retries)
    return design is not None and bool(getattr(design, need))


def feasibility_grid(
    case,
    setting: Mapping[str, Any],
    x: tuple[str, Any],
    y: tuple[str, Any],
    *,
    progress: Callable[[int, int], None] | None = None,
) -> np.ndarray:
    """The state of the design at every (y, x) of a grid, the other parameters at ``setting``.

    Parameters
    ----------
    case, setting
        As for :func:`attempt` (``setting``: the other parameters).
    x, y : (str, array_like)
        Parameter name and values of the columns and of the rows (at most :data:`MAX_CELLS` cells).
    progress : callable, optional
        Called as ``progress(done, total)`` after each design.

    Returns
    -------
    ndarray of int, shape (len(y values), len(x values))
        :data:`CERTIFIED`, :data:`NOT_CERTIFIED` or :data:`INFEASIBLE` (no design, or not admissible).
    """
    (x_key, xs), (y_key, ys) = x, y
    xs, ys = as_vector(f"{x_key} values", xs), as_vector(f"{y_key} values", ys)
    if xs.size * ys.size > MAX_CELLS:
        raise InvalidInput("grid", f"{ys.size}×{xs.size}", f"must have at most {MAX_CELLS} cells")
    case = _case(case)
    return _state_grid(case, case.parse(setting), x_key, xs, y_key, ys, progress=progress)


def largest(  # noqa: PLR0913 (public keyword API)
    case,
    setting: Mapping[str, Any],
    key: str,
    lo: float,
    hi: float,
    *,
    tol: float | None = None,
    step: float | None = None,
    need: str = "certified",
    form: str | None = None,
    retries: int = 0,
    as_value: Callable[[float], Any] | None = None,
) -> float:
    """The largest value of ``key`` in [lo, hi] with a certified (or feasible) design, by bisection.

    Parameters
    ----------
    case, setting, form, retries
        As for :func:`attempt` (``setting``: the other parameters).
    key : str
        The parameter searched.
    lo, hi : float
        The bracket: ``lo`` must pass.
    tol : float, optional
        Stop when the bracket [passes, fails] is at most ``tol`` wide.
    step : float, optional
        Instead of ``tol``: search only the multiples of ``step`` (``lo`` and ``hi`` must be multiples).
    need : {"certified", "feasible"}
        See :func:`certified_at`.
    as_value : callable, optional
        The parameter's value for a searched number (e.g. ``lambda s: (s, s)`` for a vector).

    Returns
    -------
    float
        The last number that passed, never an untested midpoint: ``hi`` if it passes, else within ``tol``
        (one ``step``) below a number that fails. The search assumes one boundary in [lo, hi]; it tests
        ``lo``, ``hi`` and at most ``ceil(log2((hi − lo)/tol))`` midpoints (checked before the first).

    Raises
    ------
    InvalidInput
        Before any solve: a bound that the case does not admit, ``lo ≥ hi``, neither or both of ``tol``
        and ``step``, or a bracket that needs more than ``MAX_BISECTION`` halvings.
    InfeasibleDesign
        When ``lo`` itself has no such design.
    """
    return _search(case, setting, key, (lo, hi), _Search(tol, step, need, form, retries, as_value))


def smallest(  # noqa: PLR0913 (public keyword API)
    case,
    setting: Mapping[str, Any],
    key: str,
    lo: float,
    hi: float,
    *,
    tol: float | None = None,
    step: float | None = None,
    need: str = "certified",
    form: str | None = None,
    retries: int = 0,
    as_value: Callable[[float], Any] | None = None,
) -> float:
    """The smallest value of ``key`` in [lo, hi] with a certified (or feasible) design, by bisection.

    Parameters
    ----------
    case, setting, key, tol, step, need, form, retries, as_value
        As for :func:`largest`.
    lo, hi : float
        The bracket: ``hi`` must pass.

    Returns
    -------
    float
        The mirror of :func:`largest`: ``lo`` if it passes, else within ``tol`` above a number that fails.

    Examples
    --------
    >>> round(smallest("saturation-demo", {}, "u_max", 0.05, 3.0, tol=1e-3), 2)
    0.5
    """
    return _search(
        case, setting, key, (lo, hi), _Search(tol, step, need, form, retries, as_value), downward=True
    )


def _grid_index(name: str, value: float, step: float) -> int:
    k = round(value / step)
    if not math.isclose(value, k * step, rel_tol=1e-9, abs_tol=1e-12):
        raise InvalidInput(name, value, f"must be a multiple of step = {step:g}")
    return k


class _Search(NamedTuple):
    """How :func:`largest` and :func:`smallest` search: the resolution and the verdict asked of a value."""

    tol: float | None
    step: float | None
    need: str
    form: str | None
    retries: int
    as_value: Callable[[float], Any] | None


def _search(case, setting, key: str, bracket: tuple[float, float], how: _Search, downward=False) -> float:
    """Bisection between a passing end and a failing one (``downward``: the passing end is ``hi``)."""
    tol, step, need, form, retries, as_value = how
    case, need = _case(case), _check_need(need)
    lo, hi = as_scalar("lo", bracket[0]), as_scalar("hi", bracket[1])
    if not lo < hi:
        raise InvalidInput("hi", hi, f"must exceed lo = {lo:g}")
    if (tol is None) == (step is None):
        raise InvalidInput("tol", tol, "give tol or step (one of them)")
    value = as_value or (lambda t: t)
    if step is None:
        ends, width, scale = (lo, hi), as_positive("tol", tol), 1.0
    else:
        scale, width = as_positive("step", step), 1
        ends = (_grid_index("lo", lo, scale), _grid_index("hi", hi, scale))
    halvings = bisection_budget(*map(float, ends), width, names=f"({key}: hi - lo)/{step or 'tol'}")
    base = case.parse(setting)
    for t in ends:
        case.parse({**base, key: value(t * scale)})
    good, bad = ends[::-1] if downward else ends

    def passes(t) -> bool:
        return certified_at(case, {**base, key: value(t * scale)}, need=need, form=form, retries=retries)

    if not passes(good):
        raise InfeasibleDesign(
            case.name,
            f"no {need} design at {key} = {good * scale:g}, the {'upper' if downward else 'lower'} end",
            {key: value(good * scale)},
            hint=f"search a bracket whose {'hi' if downward else 'lo'} has a {need} design",
        )
    if passes(bad):
        return bad * scale
    for _ in range(halvings):
        if abs(bad - good) <= width:
            break
        mid = (good + bad) // 2 if step is not None else 0.5 * (good + bad)
        good, bad = (mid, bad) if passes(mid) else (good, mid)
    return good * scale
