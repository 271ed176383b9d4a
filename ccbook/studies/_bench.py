"""The speed figures (README, Conventions: Speed), measured by ``python -m ccbook bench``.

Speed is a lesson of the workbook (a slider must answer at once) but it is measured here, on
demand, and never asserted in tests: absolute times on shared machines drift. Ratios measured in
the same run (rebuild ÷ re-solve, re-solve ÷ the solver's own time) are the robust figures.

The solver's own time of a re-solve is the sum of the solver's own ``solve_time`` over every solve the
re-solve makes (a case's design may solve several problems); :func:`ccbook.lmi._clock.solver_clock`
collects it while a measurement runs and leaves cvxpy as it was afterwards.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from statistics import median

import numpy as np

import ccbook.limits as limits
from ccbook._validation import as_count
from ccbook.cases import get_case
from ccbook.cases._bench_settings import bench_of
from ccbook.lmi._clock import solver_clock
from ccbook.loops import simulate
from ccbook.sim._controllers import SaturatedLinear
from ccbook.sim.plants import LinearPlant
from ccbook.views._blit import Blitter
from ccbook.views._canvas import panel_figure, prepare_draw

__all__ = ["bench_case", "bench_engine", "bench_falsify", "check_runs", "solver_clock", "FALSIFY", "TARGETS"]

#: Targets the issues set (milliseconds), reported beside the measurements.
TARGETS = {"engine": {"simulate_ms": 10.0}}


def _resolve_times(case, settings, runs: int) -> tuple[list[float], list[float]]:
    """Wall time of each re-solve and, beside it, the solver's own time within it (ms)."""
    wall, own = [], []
    for i in range(runs):
        with solver_clock() as clock:
            start = time.perf_counter()
            case.design(settings[i % len(settings)])
            wall.append(1e3 * (time.perf_counter() - start))
        own.append(1e3 * sum(clock))
    return wall, own


def check_runs(runs) -> int:
    """``runs`` as an integer in 1 … ``MAX_BENCH_RUNS``, checked before anything is timed."""
    return as_count("runs", runs, 1, limits.MAX_BENCH_RUNS)


def _times(fn: Callable[[int], object], runs: int) -> list[float]:
    out = []
    for i in range(runs):
        start = time.perf_counter()
        fn(i)
        out.append(1e3 * (time.perf_counter() - start))
    return out


def bench_engine(runs: int = 20) -> dict:
    """A 10 s Euler run at dt = 1e-3 of a 3-state plant under a saturated linear law (compiled).

    One run before the timed ones loads (or compiles) the loop.

    The plant is the saturation demo's inverted pendulum with an integral state (ẋ₃ = −x₁); the gain
    is python-control's LQR gain for Q = I, R = 1.
    """
    from control import lqr

    A = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    B = np.array([[0.0], [1.0], [0.0]])
    runs = check_runs(runs)
    K, _, _ = lqr(A, B, np.eye(3), np.eye(1))
    plant = LinearPlant(A, B)
    law = SaturatedLinear(-np.asarray(K), 1.0)
    ms = _times(lambda i: simulate(plant, law, [0.2, 0.0, 0.0], t_final=10.0, dt=1e-3), runs + 1)[1:]
    return {"simulate_ms": median(ms), "runs": runs, "target_ms": TARGETS["engine"]["simulate_ms"]}


def bench_case(name: str, runs: int = 20) -> dict:
    """Medians over ``runs`` of the design, re-solve, rebuild, simulation and slider cycle of a case.

    Returns
    -------
    dict
        ``first_design_ms`` (one cold build and solve, including compilation), ``resolve_ms`` and
        beside it ``solver_ms`` (the solver's own time in the same re-solves) and their ratio
        ``resolve_over_solver``, ``rebuild_ms``, ``simulate_ms`` (10 s, the case's step), ``cycle_ms``
        (re-solve, simulate and redraw on the panel's Agg figure, 840 px wide, as the panel redraws:
        :class:`~ccbook.views._blit.Blitter`),
        ``rebuild_over_resolve``, the case's own figures (``extra``), ``runs`` and ``targets`` (the
        issues' targets for some of these keys).
    """
    runs = check_runs(runs)
    case, bench = get_case(name), bench_of(name)
    settings = [case.parse(s) for s in bench.settings]
    start = time.perf_counter()
    design = case.design(settings[0])
    first = 1e3 * (time.perf_counter() - start)
    resolve, own = _resolve_times(case, settings, runs)
    rebuild = _times(lambda i: case.rebuild(settings[i % len(settings)]), runs)
    ten = dict(settings[0], t_final=10.0)
    sim = _times(lambda i: case.simulate(ten, design=design), runs + 1)[1:]  # the first loads the loop
    fig = panel_figure(case.explore_figsize)
    artists = case.explore_figure(fig, settings[0])
    memo: dict = {}
    blitter = Blitter(fig)

    def cycle(i):
        case.explore_render(artists, case.explore_compute(settings[i % len(settings)]))
        # as the panel does: lay out again only when the text needs it, blit when the frame holds
        blitter.draw(force=prepare_draw(fig, memo))

    cyc = _times(cycle, runs + 1)[1:]
    row = {
        "first_design_ms": first,
        "resolve_ms": median(resolve),
        "solver_ms": median(own),
        "resolve_over_solver": median(r / o for r, o in zip(resolve, own) if o > 0)
        if any(own)
        else float("nan"),
        "rebuild_ms": median(rebuild),
        "simulate_ms": median(sim),
        "cycle_ms": median(cyc),
        "rebuild_over_resolve": median(rebuild) / median(resolve),
    }
    if bench.extra is not None:
        row.update(bench.extra(case, settings, runs))
    row["runs"] = runs
    row["targets"] = dict(bench.targets)
    return row


#: Issue 17's falsification figures: case → (runs over the thesis horizon, target seconds).
FALSIFY = {
    "pendulum": (10_000, 10.0),
    "ip-example": (2_000, 60.0),
    "omr": (2_000, 60.0),
    "umr-lemniscate": (2_000, 60.0),
    "umr-sine": (2_000, 60.0),
    "umr-et": (2_000, 60.0),
}


def bench_falsify(runs: int | None = None, case: str = "pendulum") -> dict:
    """One :func:`ccbook.studies.falsification.falsify` call of ``case`` over its default horizon.

    Parameters
    ----------
    runs : int, optional
        Runs to attack with (default: the case's figure in :data:`FALSIFY`, 2,000 for a case not there).
    case : str
        The case name.

    Returns
    -------
    dict
        The wall time ``seconds`` (beside ``target_s``, scaled to ``runs`` from the figure in
        :data:`FALSIFY`), ``runs_per_second``, the runs also integrated by the RK4 reference and the
        violations found (none, for a certified default design).
    """
    from ccbook.studies.falsification import falsify

    base, target = FALSIFY.get(case, (2_000, 60.0))
    runs = base if runs is None else runs
    report = falsify(case, runs=runs, seed=0)
    return {
        "case": case,
        "runs": runs,
        "reference_runs": report["reference"]["runs"] if "reference" in report else 0,
        "t_final": report["t_final"],
        "seconds": report["seconds"],
        "runs_per_second": runs / report["seconds"],
        "violations": report["violations"],
        "target_s": target * runs / base,
    }
