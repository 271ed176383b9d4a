"""numba's one-off costs for every kernel together: the first compile and the load from its cache.

Each figure is measured in a fresh Python process with its own numba cache folder
(``NUMBA_CACHE_DIR``, a temporary folder, so the checkout's own cache is neither used nor touched).
The process first solves every case's design (not timed), then times, for every case, one short run
through :func:`ccbook.loops.simulate` and one falsification batch of two runs (Euler and the RK4
reference): every compiled loop the workbook has, once per case. The first process finds an empty
cache (``compile_s``: numba compiles everything); the second the cache the first left (``load_s``:
numba loads it). Both include the short runs themselves, a few milliseconds.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["compile_times", "warm_every_loop", "TARGETS"]

#: Issue 17's targets (seconds): the first compile of all kernels, their load from the cache.
TARGETS = {"compile_s": 10.0, "load_s": 0.5}

#: The horizon of the timed runs (seconds): long enough for one sample of every sampled law.
_SHORT = 0.6


def warm_every_loop() -> float:
    """Seconds spent in every case's short run and two-run attack, after its design (module notes)."""
    from ccbook.cases import case_names, get_case
    from ccbook.studies.falsification import falsify

    prepared = []
    for name in case_names():
        case = get_case(name)
        setting = case.parse({"t_final": _SHORT})
        prepared.append((case, setting, case.design(setting)))
    start = time.perf_counter()
    for case, setting, design in prepared:
        case.run(design, setting)
        falsify(case, runs=2, seed=0, setting=dict(setting), design=design, reference_share=1.0)
    return time.perf_counter() - start


_PROBE = "from ccbook.studies._compile_bench import warm_every_loop; print(warm_every_loop())"


def compile_times(timeout: float = 900.0) -> dict[str, float]:
    """``compile_s`` (an empty numba cache) and ``load_s`` (the cache that left), each in a fresh process.

    Parameters
    ----------
    timeout : float
        Seconds each process may take before the measurement is abandoned with an error.

    Returns
    -------
    dict
        ``compile_s``, ``load_s`` and their ``targets``.
    """
    root = str(Path(__file__).resolve().parents[2])
    out: dict = {}
    with tempfile.TemporaryDirectory() as cache:
        path = os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH", "")) if p)
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=path)
        for key in ("compile_s", "load_s"):
            done = subprocess.run(
                [sys.executable, "-c", _PROBE],
                env=env,
                capture_output=True,
                text=True,
                check=True,
                timeout=timeout,
            )
            out[key] = float(done.stdout.split()[-1])
    out["targets"] = dict(TARGETS)
    return out
