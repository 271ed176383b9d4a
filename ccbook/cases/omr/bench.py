"""The speed figures of case ``omr`` beside the generic ones (``python -m ccbook bench omr``).

The Explore slider simulates the thesis's 70 s horizon; the figures time that run through the one
loop (:func:`ccbook.loops.simulate`, compiled) and through the plain-Python engine on the same
objects, and give numba's one-off costs, each measured in a fresh Python process:
``compile_cold_ms`` (an empty cache: numba compiles the closed loop and every kernel it calls) and
``load_warm_ms`` (the cache that run left: numba loads it); the design is solved first and not timed.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from statistics import median
from typing import Any

from ccbook.sim import engine

__all__ = ["omr_bench", "compile_times"]

_PROBE = (  # the design is solved first: the time is numba's (compile or load) and the short run alone
    "import time; from ccbook.cases import get_case; case = get_case('omr'); "
    "p = case.parse({'t_final': 0.01}); d = case.design(p); t = time.perf_counter(); case.run(d, p); "
    "print(1e3 * (time.perf_counter() - t))"
)


def compile_times() -> dict[str, float]:
    """``compile_cold_ms`` and ``load_warm_ms`` of the OMR's closed loop, each in a fresh process."""
    root = str(Path(__file__).resolve().parents[3])
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(
            os.environ,
            NUMBA_CACHE_DIR=cache,
            PYTHONPATH=os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]),
        )
        for key in ("compile_cold_ms", "load_warm_ms"):
            done = subprocess.run(
                [sys.executable, "-c", _PROBE],
                env=env,
                capture_output=True,
                text=True,
                check=True,
                timeout=600,
            )
            out[key] = float(done.stdout.split()[-1])
    return out


def omr_bench(case, settings: Sequence[Mapping[str, Any]], runs: int) -> dict[str, float]:
    """The 70 s figures at the case's own horizon ``t_final`` (70 s by default).

    Returns
    -------
    dict
        ``simulate_70s_ms`` (``case.run``, compiled, median over ``runs``), ``engine_70s_ms`` (one run
        of the same plant, law and disturbance through :func:`ccbook.sim.engine.simulate`, in plain
        Python), ``engine_over_compiled`` and :func:`compile_times`.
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
    row.update(compile_times())
    return row
