"""Algorithm 5.2: the largest sampling period h in [h_min, h_max] whose LMIs pass, by two searches.

Both take ``test(h) -> (t, found)``: the margin t of the LMIs at h and a solution, ``found`` ``None`` when
h fails (:func:`ccbook.methods.sampled._krasovskii.margin_test`). Lemma 9 (the period h̄) uses either;
Lemma 8's largest hold uses the first.

:func:`largest_feasible` cuts the bracket [h_min, h_max] (the printed algorithm with its branches the
right way round) until it is shorter than ``tol``; it returns the last h that passed.

:func:`grid_boundary` searches the fixed grid h_k = lo + k·step, k = 0 … N, N = ⌊(hi − lo)/step⌋, fixed by
(lo, hi, step) alone. It returns an index k whose h_k passes while h_{k+1} fails (or k = N): a certified h̄
within one ``step`` of the boundary of the feasible periods. Where it starts changes only how many solves
it needs, not the rule: when the periods that pass form an interval [lo, h*] (the usual case) every start,
cold or warm, returns the same h̄, the largest grid point ≤ h*. If the feasible set has holes, different
starts may stop at different pass/fail pairs; each answer is still certified by its own solve.

Notes
-----
Grid, cold (``start=None``): test h_0 (it must pass) and h_N, then cut the bracket [pass, fail] where the
line through the two margins crosses zero (false position on the indices, with Illinois halving and a
midpoint cut after any cut that does not halve the bracket). Warm: test the grid point nearest
``start`` and its upper neighbour, and if the pair is not a pass/fail pair, double the stride up (or
down) until it brackets, then cut as above. Every test is at a new index strictly inside the bracket,
so at most N + 1 solves are made; in practice 2 (warm, h̄ unchanged) to about 2·log2 N.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.limits import bisection_budget

__all__ = ["largest_feasible", "grid_boundary"]


def largest_feasible(
    test: Callable[[float], tuple], lo: float, hi: float, *, tol: float, split: str = "margin", name="Lemma 9"
):
    """Algorithm 5.2 with its branches the right way round: the largest h in [lo, hi] that passes.

    Parameters
    ----------
    test : callable
        ``test(h) -> (t, found)``: the margin t and a solution, ``found`` is ``None`` when h fails.
    lo, hi : float
        h_min (must pass) and the search limit h_max.
    tol : float
        Stop when the bracket [passed, failed] is shorter than ``tol``. (The printed loop test
        ``h_b > 2εh_min`` never ends, since h_b ≥ h_min.)
    split : {"margin", "midpoint"}
        The midpoint (bisection) or where the line through the margins at the ends crosses zero
        (false position with Illinois halving, tol/2 inside the bracket, and, after the midpoint's
        count of cuts, a midpoint cut after any that does not halve it); "margin" needs fewer solves.
    name : str
        The lemma whose LMIs ``test`` solves, named by the error.

    Returns
    -------
    (h, found, tests)
        h is the last h that passed (never an untested midpoint); ``tests`` counts the solves.

    Raises
    ------
    InfeasibleDesign
        When the LMIs fail already at ``lo``.
    InvalidInput
        Before any solve, if ``tol`` needs more than ``MAX_BISECTION`` halvings (at most 3× as many tests).
    """
    if split not in ("margin", "midpoint"):
        raise InvalidInput("split", split, "must be 'margin' or 'midpoint'")
    halvings = bisection_budget(lo, hi, tol)
    t_lo, best = test(lo)
    tests = 1
    if best is None:
        raise InfeasibleDesign(name, f"the LMIs fail already at h = h_min = {lo:g} (margin t = {t_lo:.3g})")
    t_hi, side = np.nan, 0
    if split == "margin":
        t_hi, found = test(hi)
        tests += 1
        if found is not None:
            return hi, found, tests
    halve_next = False
    for k in range(3 * halvings):
        if hi - lo <= tol:
            break
        h, width = 0.5 * (lo + hi), hi - lo
        if split == "margin" and not halve_next and np.isfinite(t_hi) and t_lo > t_hi:
            h = lo + (hi - lo) * t_lo / (t_lo - t_hi)
            h = min(max(h, lo + 0.5 * tol), hi - 0.5 * tol)
        t, found = test(h)
        tests += 1
        if found is None:
            hi, t_hi = h, t
            t_lo = 0.5 * t_lo if side < 0 else t_lo
            side = -1
        else:
            lo, t_lo, best = h, t, found
            t_hi = 0.5 * t_hi if side > 0 else t_hi
            side = 1
        halve_next = k >= halvings and not halve_next and hi - lo > 0.5 * width
    return lo, best, tests


def grid_boundary(
    test: Callable[[float], tuple], lo: float, hi: float, *, step: float, start: float | None = None
):
    """The grid period h_k = lo + k·step that passes with h_{k+1} failing, cold or warm (module notes).

    Parameters
    ----------
    test : callable
        ``test(h) -> (t, found)``: the margin t and a solution, ``found`` is ``None`` when h fails.
    lo, hi : float
        h_min and the search limit h_max; the grid is lo, lo + step, …, ≤ hi.
    step : float
        The grid spacing (Algorithm 5.2's tolerance).
    start : float, optional
        A previous h̄ to search from (warm start); ``None`` brackets [lo, hi] (cold).

    Returns
    -------
    (h, found, tests, h_fail)
        h the certified grid period, ``found`` its solution, ``tests`` the solves made, and
        ``h_fail`` = h + step, the tested neighbour that fails (``nan`` when h is the last grid point).

    Raises
    ------
    InfeasibleDesign
        When h_0 = lo fails (cold), or every grid point below ``start`` fails down to lo (warm).
    InvalidInput
        Before any solve, if the grid needs more than ``MAX_BISECTION`` halvings, or ``start`` is not
        finite.

    Examples
    --------
    >>> def test(h):
    ...     return 0.3 - h, ("ok" if h <= 0.3 else None)
    >>> h, found, tests, h_fail = grid_boundary(test, 0.01, 1.0, step=0.01)
    >>> round(h, 3), found, tests, round(h_fail, 3)
    (0.3, 'ok', 5, 0.31)
    >>> h, found, tests, h_fail = grid_boundary(test, 0.01, 1.0, step=0.01, start=0.3)
    >>> round(h, 3), found, tests, round(h_fail, 3)
    (0.3, 'ok', 2, 0.31)
    """
    bisection_budget(lo, hi, step)
    last = int(math.floor((hi - lo) / step * (1 + 1e-12)))
    seen: dict[int, tuple] = {}

    def at(k: int) -> tuple:
        seen[k] = test(lo + k * step)
        return seen[k]

    if start is None:
        k_pass, k_fail = _cold(at, last)
    else:
        if not np.isfinite(start):
            raise InvalidInput("start", start, "must be a finite period (a previous h̄) or None")
        k_pass, k_fail = _warm(at, last, min(max(int(round((start - lo) / step)), 0), last))
    if k_fail is not None:
        k_pass = _refine(at, seen, k_pass, k_fail)
    h = lo + k_pass * step
    h_fail = lo + (k_pass + 1) * step if k_pass < last else float("nan")
    return h, seen[k_pass][1], len(seen), h_fail


def _fails_at_lo(seen_t: float) -> InfeasibleDesign:
    return InfeasibleDesign("Lemma 9", f"the LMIs fail already at h = h_min (margin t = {seen_t:.3g})")


def _cold(at, last: int) -> tuple[int, int | None]:
    t0, found = at(0)
    if found is None:
        raise _fails_at_lo(t0)
    if last == 0 or at(last)[1] is not None:
        return last, None
    return 0, last


def _warm(at, last: int, k: int) -> tuple[int, int | None]:
    t, found = at(k)
    stride = 1
    if found is not None:  # pass: climb until a failure brackets the boundary
        while k < last:
            up = min(k + stride, last)
            if at(up)[1] is None:
                return k, up
            k, stride = up, 2 * stride
        return last, None
    while k > 0:  # fail: descend until a pass
        down = max(k - stride, 0)
        t_down, found = at(down)
        if found is not None:
            return down, k
        k, stride = down, 2 * stride
    raise _fails_at_lo(t)


def _refine(at, seen: dict, k_pass: int, k_fail: int) -> int:
    """Cut the index bracket [pass, fail] down to neighbours (false position, Illinois, midpoint fallback)."""
    t_lo, t_hi = seen[k_pass][0], seen[k_fail][0]
    side, halve_next = 0, False
    while k_fail - k_pass > 1:
        width = k_fail - k_pass
        k = (k_pass + k_fail) // 2
        if not halve_next and np.isfinite(t_hi) and t_lo > t_hi:
            k = k_pass + int(round(width * t_lo / (t_lo - t_hi)))
        k = min(max(k, k_pass + 1), k_fail - 1)
        t, found = at(k)
        if found is None:
            k_fail, t_hi = k, t
            t_lo = 0.5 * t_lo if side < 0 else t_lo
            side = -1
        else:
            k_pass, t_lo = k, t
            t_hi = 0.5 * t_hi if side > 0 else t_hi
            side = 1
        halve_next = not halve_next and k_fail - k_pass > width // 2
    return k_pass
