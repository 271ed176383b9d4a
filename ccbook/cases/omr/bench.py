"""The speed figures of case ``omr`` beside the generic ones (``python -m ccbook bench omr``).

The Explore slider simulates the thesis's 70 s horizon; the figures compare the compiled loop of
:mod:`ccbook.cases.omr.compiled` with the generic engine on the reference objects, and give numba's
one-off costs, each measured in a fresh Python process: ``compile_cold_ms`` (an empty cache: numba
compiles the loop) and ``load_warm_ms`` (the cache that run left: numba loads it), both including
the import of numba (not of the package).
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

from ccbook.sim.engine import simulate

__all__ = ["omr_bench", "compile_times"]

_PROBE = (  # the package is imported first: the time is numba's (import, compile or load) alone
    "import time, ccbook.cases; t = time.perf_counter(); from ccbook.cases.omr.compiled import compile_loop; "
    "compile_loop(); print(1e3 * (time.perf_counter() - t))"
)


def compile_times() -> dict[str, float]:
    """``compile_cold_ms`` and ``load_warm_ms`` of :func:`compile_loop`, each in a fresh process."""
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
        ``simulate_70s_ms`` (compiled, median over ``runs``), ``engine_70s_ms`` (one run through the
        engine), ``engine_over_compiled`` and :func:`compile_times`.
    """
    params = dict(settings[0])
    design = case.design(params)
    fast = []
    for _ in range(runs):
        start = time.perf_counter()
        case.run(design, params, record=False)
        fast.append(1e3 * (time.perf_counter() - start))
    x0 = case.initial_state(params)
    law = case.controller(design, params, params["controller"], record=False)
    start = time.perf_counter()
    simulate(
        case.plant(params),
        law,
        x0,
        t_final=params["t_final"],
        dt=params["dt"],
        disturbance=case.disturbance(params),
    )
    engine = 1e3 * (time.perf_counter() - start)
    row = {
        "simulate_70s_ms": median(fast),
        "engine_70s_ms": engine,
        "engine_over_compiled": engine / median(fast),
    }
    row.update(compile_times())
    return row
