"""The speed figures of case ``ip-example`` beside the generic ones (``python -m ccbook bench``)."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from ccbook.cases._setting import Setting

__all__ = ["ip_bench"]


def ip_bench(case, settings: Sequence[Setting], runs: int) -> dict[str, float]:
    """One MPC step, and the 10 s switched loop against MPC-always, measured in the same run."""
    setting = settings[0]
    design = case.design(setting)
    repeats = max(3, runs // 4)
    times = {"switched": [], "mpc": []}
    steps, share = [], []
    for _ in range(repeats):
        for name in ("switched", "mpc"):
            start = time.perf_counter()
            _, log = case.logged_run(design, setting, name)
            times[name].append(1e3 * (time.perf_counter() - start))
            if name == "mpc":
                steps.extend(log["mpc_ms"])
            else:
                share.append(1.0 - float(np.mean(log["mode"])))
    switched, always = np.median(times["switched"]), np.median(times["mpc"])
    return {
        "switched_10s_ms": float(switched),
        "mpc_always_10s_ms": float(always),
        "mpc_over_switched": float(always / switched),
        "mpc_step_ms": float(np.median(steps)),
        "mpc_share_switched": float(np.median(share)),
    }
