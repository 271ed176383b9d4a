"""The falsification harness: attack a case's design with many vectorised worst-case runs.

Tolerances (``TOLERANCES``): a run violates

- ``level``      when max xᵀRx over the horizon exceeds 1 + 1e-9 (it left the certified set);
- ``state``      when max_i b_i x exceeds 1 + 1e-9 (a state constraint);
- ``input``      when max_j |u_j|/u_max,j exceeds 1 + 1e-9 (the commanded input, before any actuator);
- ``h_min``      when two updates of a sampled law are closer than h_min(1 − 1e-9);
- ``diverged``   when the state blew up;
- a model's further ``checks`` (e.g. ``enclosure`` of chapter 4) when their value exceeds 1 + 1e-9
  (``CHECK_TOLERANCE``); they are not refined (the model states them for its own integration).

A fixed-step simulation of a certificate can overshoot a level set by O(dt) per step, above all under
the discontinuous ISM sign law. Before an excess is called integration error, the run is repeated at
dt/2 and dt/4 (the law's step too). An excess e(dt) that does not grow from dt to dt/2, is at most
``SHRINK`` (one half) of e(dt) at dt/4, and whose first-order Richardson limit 2e(dt/4) − e(dt/2)
(the excess as dt → 0 if it is O(dt)) is at most ``LIMIT`` (5 %) of e(dt) is reported under
``integration`` (with the three values); anything else is a violation. When only the level is
exceeded, the three runs stop 0.5 s after the latest peak of xᵀRx at dt (all three measured on that
same horizon, so the largest excess is in it).
The h_min kind is a property of the law, not of the step: never refined.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.studies.falsification.runner import Outcome, check_work, integrate
from ccbook.studies.falsification.scenarios import draw
from ccbook.validation import as_scalar

__all__ = ["falsify", "TOLERANCES", "CHECK_TOLERANCE", "SHRINK", "LIMIT", "MAX_RUNS"]

TOLERANCES = {"level": 1e-9, "state": 1e-9, "input": 1e-9, "h_min": 1e-9}
CHECK_TOLERANCE = 1e-9
SHRINK = 0.5
LIMIT = 0.05
MAX_RUNS = 100_000
_MAX_REFINED = 2000
_KINDS = ("level", "state", "input", "h_min", "diverged")


def _excess(model, out: Outcome) -> dict[str, np.ndarray]:
    ex = {
        "level": out.level - 1.0,
        "state": out.constraint - 1.0,
        "input": out.input - 1.0,
        "diverged": np.where(out.diverged, np.inf, -np.inf),
    }
    ex.update({kind: value - 1.0 for kind, value in out.extra.items()})
    if model.h_min is not None:
        ex["h_min"] = np.where(np.isfinite(out.gap), 1.0 - out.gap / model.h_min, -np.inf)
    return ex


def _violations(ex: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {k: v > TOLERANCES.get(k, CHECK_TOLERANCE) for k, v in ex.items()}


def _refine(model, sc, rows, method, viol, out):
    """Repeat ``rows`` at dt, dt/2 and dt/4: which excesses shrink with dt (module notes)."""
    rows = rows[:_MAX_REFINED]
    sub = sc.take(rows)
    horizon = None
    if not (viol["state"][rows].any() or viol["input"][rows].any()):
        horizon = min(model.t_final, float(out.peak[rows].max()) + 0.5)
    runs = [
        _excess(model, integrate(model, sub, model.dt / f, method=method, t_final=horizon)) for f in (1, 2, 4)
    ]
    shrinks = {}
    for kind in ("level", "state", "input"):
        e1, e2, e4 = (r[kind] for r in runs)
        ok = (e2 <= np.maximum(e1, 0.0) + 1e-12) & (e4 <= SHRINK * e1) & (2.0 * e4 - e2 <= LIMIT * e1)
        shrinks[kind] = (rows, ok, np.column_stack([e1, e2, e4]))
    return shrinks


def _finite(value) -> float | None:
    """A float for the report, None where there is no finite value (strict JSON has no ±inf)."""
    value = float(value)
    return value if np.isfinite(value) else None


def _parse_replay(replay: str) -> tuple[int, int]:
    try:
        seed, index = (int(v) for v in str(replay).split(":"))
    except ValueError:
        raise InvalidInput("replay", replay, "must be a run id SEED:INDEX as printed by falsify") from None
    if index < 0:
        raise InvalidInput("replay", replay, "the run index must be ≥ 0")
    return seed, index


def _summary(model, sc, ex, viol, shrink, label) -> dict[str, Any]:
    counts, integration, worst, violating = {}, {}, {}, {}
    for kind in _KINDS + tuple(k for k in viol if k not in _KINDS):
        if kind not in viol:
            continue
        bad = viol[kind].copy()
        if kind in shrink:
            rows, ok, values = shrink[kind]
            integration[kind] = int(np.sum(bad[rows] & ok))
            bad[rows[ok]] = False
        counts[kind] = int(bad.sum())
        if bad.any():
            row = int(np.flatnonzero(bad)[np.argmax(ex[kind][bad])])
            worst[kind] = {"excess": _finite(ex[kind][row]), **sc.describe(row)}
            for r in np.flatnonzero(bad)[:50]:
                violating.setdefault(sc.describe(int(r))["id"], []).append(kind)
        else:
            worst[kind] = {"excess": _finite(np.max(ex[kind])) if ex[kind].size else None}
    shrunk = {
        kind: [
            {"id": sc.describe(int(r))["id"], "excess_dt_dt2_dt4": [_finite(e) for e in v]}
            for r, o, v in zip(rows, ok, values)
            if o and viol[kind][r]
        ][:5]
        for kind, (rows, ok, values) in shrink.items()
    }
    return {
        "integrator": label,
        "runs": int(sc.index.size),
        "violations": counts,
        "integration": integration,
        "worst": worst,
        "violating_runs": [{"id": k, "kinds": v} for k, v in violating.items()],
        "shrinking_examples": {k: v for k, v in shrunk.items() if v},
    }


def falsify(
    case,
    runs: int = 200,
    seed: int = 0,
    *,
    params: Mapping[str, Any] | None = None,
    design=None,
    reference_share: float = 0.1,
    replay: str | None = None,
    form: str | None = None,
) -> dict[str, Any]:
    """Attack the design of ``case`` (a name or a :class:`~ccbook.cases.Case`) with ``runs`` simulations.

    Parameters
    ----------
    case : str or Case
    runs : int
        Number of runs (1 … 100 000), all stepped together as arrays (runs, n).
    seed : int
        Run i draws its scenario from ``default_rng([seed, i])`` (:mod:`.scenarios`).
    params : mapping, optional
        Case parameters (overrides of the defaults, text or values).
    design : Design, optional
        The design to attack (default: ``case.design(params)``).
    reference_share : float
        Share of the runs (every k-th) also integrated by the RK4 reference at dt/10.
    replay : str, optional
        A run id ``"SEED:INDEX"``: run only that scenario (same ``params`` as the report).
    form : str, optional
        The LMI form (default: the case's ``form`` parameter or its first form).

    Returns
    -------
    dict
        ``case``, ``params``, ``form``, ``certified``, ``failed_hypotheses``, ``runs``, ``seed``,
        ``tolerances``, ``engine`` and ``reference`` (each: ``violations`` kind → count,
        ``integration`` kind → count of excesses that shrink with dt, ``worst`` per kind with the
        scenario, ``violating_runs`` with their ids), ``violations`` (engine and reference together),
        ``seconds``.

    Examples
    --------
    >>> from ccbook import falsify
    >>> report = falsify("saturation-demo", runs=6, params={"t_final": 2.0})
    >>> report["certified"], sum(report["violations"].values())
    (True, 0)
    """
    from ccbook.cases import Case, get_case

    start_time = time.perf_counter()
    case = case if isinstance(case, Case) else get_case(case)
    p = case.parse(params)
    if replay is not None:
        seed, index = _parse_replay(replay)
        indices = np.array([index])
    else:
        if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)) or not 1 <= runs <= MAX_RUNS:
            raise InvalidInput("runs", runs, f"must be an integer in [1, {MAX_RUNS}]")
        indices = np.arange(int(runs))
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInput("seed", seed, "must be a non-negative integer")
    share = as_scalar("reference_share", reference_share)
    if not 0.0 <= share <= 1.0:
        raise InvalidInput("reference_share", reference_share, "must lie in [0, 1]")
    reference_share = share
    if not hasattr(case, "falsify_model"):
        raise InvalidInput("case", case.name, "has no falsification hook (Case.falsify_model)")
    if "t_final" in p and "dt" in p:  # the work the runs ask for, before the design and the draws
        steps = int(round(p["t_final"] / p["dt"]))
        check_work(indices.size, steps, 1)
        check_work(int(np.ceil(indices.size * float(reference_share))), steps, 10)
    form = case.check_form(form if form is not None else p.get("form"))
    design = design if design is not None else case.design(p, form=form)
    model = case.falsify_model(p, design)
    sc = draw(model, int(seed), indices)
    indices = sc.index
    every = 0 if reference_share == 0 else max(1, int(round(min(1.0 / reference_share, 2.0**62))))
    parts = {}
    for label, method, rows in (
        ("engine", "euler", np.arange(indices.size)),
        ("reference", "rk4", np.flatnonzero(indices % every == 0) if every else np.array([], int)),
    ):
        if rows.size == 0:
            continue
        sub = sc.take(rows)
        out = integrate(model, sub, method=method)
        ex = _excess(model, out)
        viol = _violations(ex)
        flagged = np.flatnonzero(viol["level"] | viol["state"] | viol["input"])
        shrink = _refine(model, sub, flagged, method, viol, out) if flagged.size else {}
        parts[label] = _summary(model, sub, ex, viol, shrink, label)
    total = {
        k: sum(part["violations"].get(k, 0) for part in parts.values()) for k in parts["engine"]["violations"]
    }
    return {
        "case": case.name,
        "params": {k: (list(v) if isinstance(v, tuple) else v) for k, v in p.items()},
        "form": design.form,
        "certified": design.certified,
        "failed_hypotheses": design.failures(),
        "runs": int(indices.size),
        "seed": int(seed),
        "replay": replay,
        "dt": model.dt,
        "t_final": model.t_final,
        "tolerances": {
            **TOLERANCES,
            **dict.fromkeys(model.checks, CHECK_TOLERANCE),
            "shrink": SHRINK,
            "richardson_limit": LIMIT,
        },
        "violations": total,
        **parts,
        "seconds": time.perf_counter() - start_time,
    }
