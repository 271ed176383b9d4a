"""The speed figures of case ``omr`` beside the generic ones (``python -m ccbook bench omr``).

The Explore slider simulates the thesis's 70 s horizon; the figures time that run through the one
loop (:func:`ccbook.loops.simulate`, compiled) and through the plain-Python engine on the same
objects. numba's one-off costs, for every case's kernels together, are
:mod:`ccbook.studies._compile_bench`'s.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from statistics import median
from typing import Any

from ccbook.sim import _engine as engine

__all__ = ["omr_bench"]


def omr_bench(case, settings: Sequence[Mapping[str, Any]], runs: int) -> dict[str, float]:
    """The 70 s figures at the case's own horizon ``t_final`` (70 s by default).

    Returns
    -------
    dict
        ``simulate_70s_ms`` (``case.run``, compiled, median over ``runs``), ``engine_70s_ms`` (one run
        of the same plant, law and disturbance through :func:`ccbook.sim._engine.simulate`, in plain
        Python) and ``engine_over_compiled``.
    """
    params = dict(settings[0])
    design = case.design(params)
    fast = []
    for _ in range(runs):
        start = time.perf_counter()
        case.run(design, params)
        fast.append(1e3 * (time.perf_counter() - start))
    law = case.controller(design, params, params["controller"])
    start = time.perf_counter()
    engine.simulate(
        case.plant(params),
        law,
        case.initial_state(params),
        t_final=params["t_final"],
        dt=params["dt"],
        disturbance=case.disturbance(params),
    )
    slow = 1e3 * (time.perf_counter() - start)
    row = {
        "simulate_70s_ms": median(fast),
        "engine_70s_ms": slow,
        "engine_over_compiled": slow / median(fast),
    }
    return row
