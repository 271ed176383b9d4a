"""The upper limits on work that ccbook checks before it starts any (so that nothing hangs).

Every loop whose length a reader can choose (a simulation's step count, the samples of a
sample-and-hold or interval-predictor controller, the tests of a bisection, the iterations of
Algorithm 3.1, the repetitions of the benchmark) is bounded by one of the limits below. The check
runs before the work starts and raises :class:`ccbook.errors.InvalidInput` naming the parameters,
the count they ask for and the limit. The README's section "Limits and errors" lists the same
numbers; ``ccbook.limits.LIMITS`` is the table both are read from.

========================  ==========  ===================================================================
limit                     value       bounds
========================  ==========  ===================================================================
``MAX_STEPS``             1 000 000   simulation steps, ``t_final / dt``
``MAX_SAMPLES``           100 000     controller samples, ``t_final / h`` (sample-and-hold, predictor)
``MAX_BISECTION``         40          halvings of a bisection, ``log2((h_max − h_min) / tol)``
``MAX_ALGORITHM_STEPS``   200         iterations of Algorithm 3.1 (the u_I search)
``MAX_BENCH_RUNS``        1 000       repetitions of each benchmark figure (``bench --runs``)
``MAX_MAGNITUDE``         1e6         absolute value of any number given as a case parameter
``MAX_POINTS``            1 000 000   points drawn on the boundary of a set (``Ellipsoid.boundary``)
========================  ==========  ===================================================================
"""

from __future__ import annotations

import math

from ccbook.errors import InvalidInput

__all__ = [
    "LIMITS",
    "MAX_STEPS",
    "MAX_SAMPLES",
    "MAX_BISECTION",
    "MAX_ALGORITHM_STEPS",
    "MAX_BENCH_RUNS",
    "MAX_MAGNITUDE",
    "MAX_POINTS",
    "check_count",
    "check_steps",
    "bisection_budget",
]

MAX_STEPS = 1_000_000
MAX_SAMPLES = 100_000
MAX_BISECTION = 40
MAX_ALGORITHM_STEPS = 200
MAX_BENCH_RUNS = 1_000
MAX_MAGNITUDE = 1e6
MAX_POINTS = 1_000_000

#: name → (value, what it bounds), for the README and ``cases --json``.
LIMITS = {
    "MAX_STEPS": (MAX_STEPS, "simulation steps t_final / dt"),
    "MAX_SAMPLES": (MAX_SAMPLES, "controller samples t_final / h"),
    "MAX_BISECTION": (MAX_BISECTION, "halvings of a bisection, log2((h_max - h_min) / tol)"),
    "MAX_ALGORITHM_STEPS": (MAX_ALGORITHM_STEPS, "iterations of Algorithm 3.1"),
    "MAX_BENCH_RUNS": (MAX_BENCH_RUNS, "repetitions of each benchmark figure"),
    "MAX_MAGNITUDE": (MAX_MAGNITUDE, "absolute value of a number given as a case parameter"),
    "MAX_POINTS": (MAX_POINTS, "points drawn on the boundary of a set"),
}


def check_count(names: str, count: float, limit: int, what: str) -> int:
    """``count`` rounded up, or ``InvalidInput`` if it exceeds ``limit`` (``names`` are the parameters)."""
    if not count <= limit:
        raise InvalidInput(
            names,
            count,
            f"asks for {what} {_count_text(count)}, above the limit {limit:,}",
            hint=f"ccbook bounds {what} by {limit:,} (see 'Limits and errors' in the README)",
        )
    return int(math.ceil(count))


def check_steps(t_final: float, step: float, step_name: str = "dt") -> int:
    """``t_final / step``: steps (``dt``, at most ``MAX_STEPS``) or samples (``h``, ``MAX_SAMPLES``).

    The limits are read when the check runs (a test may lower them to bound its work).

    Examples
    --------
    >>> check_steps(10.0, 1e-3)
    10000
    """
    if step_name == "dt":
        return check_count("t_final/dt", t_final / step, MAX_STEPS, "simulation steps")
    return check_count(f"t_final/{step_name}", t_final / step, MAX_SAMPLES, "controller samples")


def bisection_budget(lo: float, hi: float, tol: float, names: str = "(h_max - h_min)/tol") -> int:
    """Halvings needed to shrink [lo, hi] to ``tol``, checked against ``MAX_BISECTION``.

    The bracket must also stay wider than the float spacing at ``hi``, or a bisection could never end.

    Examples
    --------
    >>> bisection_budget(0.05, 0.5, 0.01)
    6
    """
    width = hi - lo
    if not tol > 4.0 * math.ulp(max(abs(lo), abs(hi))):
        raise InvalidInput(
            "tol", tol, f"must exceed the float spacing near {hi:g} (about {math.ulp(hi):.2g})"
        )
    if width <= tol:
        return 0
    return check_count(names, math.ceil(math.log2(width / tol)), MAX_BISECTION, "bisection halvings")


def _count_text(count: float) -> str:
    if math.isfinite(count) and count < 1e15:
        return f"{math.ceil(count):,}"
    return f"{count:.3g}"
