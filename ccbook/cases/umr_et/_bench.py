"""The speed figures of case ``umr-et`` beside the generic ones (``python -m ccbook bench``)."""

from __future__ import annotations

from collections.abc import Sequence
from statistics import median
from time import perf_counter

from ccbook.cases._setting import Setting

__all__ = ["umr_et_bench"]


def umr_et_bench(case, settings: Sequence[Setting], runs: int) -> dict[str, float]:
    """The design part of a slider cycle: the chain warm from the last h̄ (median ms, Lemma 9 solves)."""
    times, solves, last = [], [], case.design(settings[0]).scalars["h_bar"]
    for i in range(runs):
        start = perf_counter()
        d = case.chain(settings[i % len(settings)], start=last)["design"]
        times.append(1e3 * (perf_counter() - start))
        solves.append(d.scalars["lemma9_tests"])
        last = d.scalars["h_bar"]
    return {"panel_chain_ms": median(times), "panel_lemma9_solves": median(solves)}
