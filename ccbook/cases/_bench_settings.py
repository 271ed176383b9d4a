"""The benchmark's table: per case, what ``python -m ccbook bench`` alternates between and aims at.

For each case: the slider settings the benchmark alternates between, the speed targets the issues set,
and the case's own figures. The benchmark (``ccbook.bench``) reads :func:`bench_of`; the cases hold no
benchmark data. Targets are milliseconds (keys ending in ``_ms``) or ratios, keyed by the bench row.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ccbook.cases.et_example._bench import et_bench
from ccbook.cases.ip_example._bench import ip_bench
from ccbook.cases.omr._bench import omr_bench
from ccbook.cases.umr_et._bench import umr_et_bench

__all__ = ["BenchSettings", "BENCH", "bench_of"]


@dataclass(frozen=True)
class BenchSettings:
    """What the benchmark measures for one case.

    Attributes
    ----------
    settings : tuple of mapping
        Overrides of the defaults the slider cycle alternates between (parsed by the case).
    targets : mapping of str → float
        Bench row key → target (milliseconds or a ratio).
    extra : callable, optional
        ``extra(case, settings, runs) -> dict`` of case-specific figures (``settings`` parsed).
    """

    settings: tuple[Mapping[str, Any], ...] = ({},)
    targets: Mapping[str, float] = field(default_factory=dict)
    extra: Callable[..., dict[str, float]] | None = None


_UMR = BenchSettings(({}, {"kappa": 0.06}), {"cycle_ms": 80.0, "resolve_over_solver": 2.0})

BENCH: dict[str, BenchSettings] = {
    "saturation-demo": BenchSettings(
        ({"u_max": 1.0}, {"u_max": 1.2}), {"cycle_ms": 40.0, "resolve_over_solver": 2.0}
    ),
    "pendulum": BenchSettings(
        ({"u_max": 6.0, "w_bar": 4.0}, {"u_max": 6.5, "w_bar": 3.5}),
        {
            "resolve_ms": 10.0,
            "rebuild_over_resolve": 5.0,
            "simulate_ms": 2.0,
            "cycle_ms": 40.0,
            "resolve_over_solver": 2.0,
        },
    ),
    "ip-example": BenchSettings(
        ({"h": 0.2}, {"h": 0.3}),
        {
            "resolve_ms": 10.0,
            "mpc_step_ms": 10.0,
            "simulate_ms": 1000.0,
            "mpc_over_switched": 2.8,
            "cycle_ms": 150.0,
            "resolve_over_solver": 2.0,
        },
        ip_bench,
    ),
    "et-example": BenchSettings(
        ({}, {"u_max": 2.1, "w_max": 0.29}),
        {
            "lemma7_resolve_ms": 3.0,
            "lemma9_bisection_ms": 60.0,
            "cycle_ms": 80.0,
            "resolve_over_solver": 2.0,
        },
        et_bench,
    ),
    "omr": BenchSettings(
        ({"gamma": 3.0, "delta_I": 0.05}, {"gamma": 2.5, "delta_I": 0.04}),
        {"cycle_ms": 80.0, "simulate_70s_ms": 35.0, "resolve_over_solver": 2.0},
        omr_bench,
    ),
    "umr-lemniscate": _UMR,
    "umr-sine": _UMR,
    "umr-et": BenchSettings(
        ({}, {"d_max": 0.004}), {"cycle_ms": 120.0, "resolve_over_solver": 2.0}, umr_et_bench
    ),
}


def bench_of(name: str) -> BenchSettings:
    """The benchmark's settings of case ``name`` (the defaults alone, no targets, for a case not listed)."""
    return BENCH.get(name, BenchSettings())
