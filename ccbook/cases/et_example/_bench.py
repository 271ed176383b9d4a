"""The speed figures of case ``et-example`` beside the generic ones (``python -m ccbook bench``)."""

from __future__ import annotations

from collections.abc import Sequence
from statistics import median
from time import perf_counter

from ccbook.cases._setting import Setting

__all__ = ["et_bench"]


def et_bench(case, settings: Sequence[Setting], runs: int) -> dict[str, float]:
    """Lemma 7 re-solve and the whole Lemma 9 bisection, medians over ``runs`` (milliseconds)."""
    chains = [case.chain(s) for s in settings]
    obj = case.problem(settings[0])
    l7_times, l9_times = [], []
    for i in range(runs):
        s, c = settings[i % len(settings)], chains[i % len(chains)]
        start = perf_counter()
        obj.lemma7_at(c["data"], s)
        l7_times.append(1e3 * (perf_counter() - start))
        start = perf_counter()
        obj.lemma9_at(c["model_P"].vertex_systems(), c["lemma7"].matrices["X2"], c["data"], s)
        l9_times.append(1e3 * (perf_counter() - start))
    return {"lemma7_resolve_ms": median(l7_times), "lemma9_bisection_ms": median(l9_times)}
