"""The falsification harness: attack a case's design with many vectorised worst-case runs.

The runs (:mod:`._scenarios`) start at x(0), on the boundary of the certified set, at its extreme points
and, aimed, at the boundary points (and instants, for a loop that moves with its reference) and
disturbance corners where the applied law raises the level fastest at the start (V̇ = 2 xᵀR ẋ, the
case's own kernels): a law that is not certified, such as the boundary layer (116), is caught where
it leaves the set (issue 18 §1b), which random boundary starts miss.

Tolerances (``TOLERANCES``): a run violates

- ``level``      when max xᵀRx over the horizon exceeds 1 + 1e-9 (it left the certified set);
- ``state``      when max_i b_i x exceeds 1 + 1e-9 (a state constraint);
- ``input``      when max_j |u_j|/u_max,j exceeds 1 + 1e-9 (the commanded input, before any actuator);
- ``h_min``      when two updates of a sampled law are closer than h_min(1 − 1e-9);
- ``diverged``   when the state blew up;
- a model's further ``checks`` (e.g. ``enclosure`` of chapter 4) when their value exceeds 1 + 1e-9
  (``CHECK_TOLERANCE``); they are not refined (the model states them for its own integration).

A fixed-step simulation of a certificate can overshoot a level set by O(dt) per step, above all under
the discontinuous ISM sign law. A flagged run is therefore examined before it is called a violation
(:mod:`._refine`, each stage bounded): repeated at dt/2, dt/4 (an excess that shrinks as O(dt) is
``integration`` error), the rest at dt/8, dt/16 (the same test one octave down), and the rest of a
discontinuous ISM law's runs integrated in ideal sliding by ``solve_ivp`` (:mod:`.sliding`: the
equivalent control; an excess that shrinks with dt while the ideal motion exists and stays within
1 + 1e-7 is ``chattering``). Anything else is a violation. The report lists each dismissed run with
the rule that dismissed it (``dismissed``) and the ideal-sliding runs (``ideal_sliding``).
The h_min kind is a property of the law, not of the step: never refined.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook._validation import as_scalar, setting_keyword
from ccbook.errors import InvalidInput
from ccbook.studies.falsification._held import covers, held_report
from ccbook.studies.falsification._refine import FACTORS, IDEAL_TOL, LIMIT, RULES, SHRINK, refine
from ccbook.studies.falsification._runner import Outcome, check_work, integrate
from ccbook.studies.falsification._scenarios import draw, referenced

__all__ = ["falsify", "TOLERANCES", "CHECK_TOLERANCE", "SHRINK", "LIMIT", "MAX_RUNS", "MAX_HELD"]

TOLERANCES = {"level": 1e-9, "state": 1e-9, "input": 1e-9, "h_min": 1e-9}
CHECK_TOLERANCE = 1e-9
MAX_RUNS = 100_000
MAX_HELD = 3
_LISTED = 200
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


def _runs(runs, seed, replay) -> tuple[int, np.ndarray]:
    """The seed and the run indices asked for (``replay``: one run), checked."""
    if replay is not None:
        seed, index = _parse_replay(replay)
        indices = np.array([index])
    else:
        if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)) or not 1 <= runs <= MAX_RUNS:
            raise InvalidInput("runs", runs, f"must be an integer in [1, {MAX_RUNS}]")
        indices = np.arange(int(runs))
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInput("seed", seed, "must be a non-negative integer")
    return seed, indices


def _summary(model, sc, ex, viol, verdicts, label) -> dict[str, Any]:
    counts, integration, chattering, worst, violating = {}, {}, {}, {}, {}
    for kind in _KINDS + tuple(k for k in viol if k not in _KINDS):
        if kind not in viol:
            continue
        bad = viol[kind].copy()
        if kind in verdicts:
            v = verdicts[kind]
            flagged = bad[v.rows]
            integration[kind] = int(np.sum(flagged & (v.dismissed(RULES[0]) | v.dismissed(RULES[1]))))
            chattering[kind] = int(np.sum(flagged & v.dismissed(RULES[2])))
            bad[v.rows[v.dismissed()]] = False
        counts[kind] = int(bad.sum())
        if bad.any():
            row = int(np.flatnonzero(bad)[np.argmax(ex[kind][bad])])
            worst[kind] = {"excess": _finite(ex[kind][row]), **sc.describe(row)}
            for r in np.flatnonzero(bad)[:50]:
                violating.setdefault(sc.describe(int(r))["id"], []).append(kind)
        else:
            worst[kind] = {"excess": _finite(np.max(ex[kind])) if ex[kind].size else None}
    return {
        "integrator": label,
        "runs": int(sc.index.size),
        "violations": counts,
        "integration": integration,
        "chattering": chattering,
        "worst": worst,
        "violating_runs": [{"id": k, "kinds": v} for k, v in violating.items()],
        "shrinking_examples": _examples(sc, viol, verdicts),
        "dismissed": _dismissed(sc, viol, verdicts),
        "ideal_sliding": _ideal(sc, verdicts),
    }


def _examples(sc, viol, verdicts) -> dict[str, list]:
    """Up to five runs per kind dismissed as integration error, with their excesses at dt, dt/2, dt/4."""
    out = {}
    for kind, v in verdicts.items():
        rows = [i for i in np.flatnonzero(v.dismissed(RULES[0])) if viol[kind][v.rows[i]]][:5]
        if rows:
            out[kind] = [
                {
                    "id": sc.describe(int(v.rows[i]))["id"],
                    "excess_dt_dt2_dt4": [_finite(e) for e in v.values[i, :3]],
                }
                for i in rows
            ]
    return out


def _dismissed(sc, viol, verdicts) -> dict[str, Any]:
    """Each flagged run not called a violation (the first 200), with the rule and its excesses at dt/f."""
    listed = [
        {
            "id": sc.describe(int(v.rows[i]))["id"],
            "kind": kind,
            "rule": str(v.rule[i]),
            "excess_at_dt_over": {str(f): _finite(e) for f, e in zip(FACTORS, v.values[i]) if np.isfinite(e)},
        }
        for kind, v in verdicts.items()
        for i in np.flatnonzero(v.dismissed())
        if viol[kind][v.rows[i]]
    ]
    by_rule = {rule: sum(item["rule"] == rule for item in listed) for rule in RULES}
    return {"by_rule": by_rule, "runs": listed[:_LISTED], "listed": min(len(listed), _LISTED)}


def _ideal(sc, verdicts) -> list[dict]:
    """The runs integrated in ideal sliding, what they reached."""
    v = verdicts.get("level")
    return [{"id": sc.describe(r)["id"], **report} for r, report in (v.ideal.items() if v else ())]


@setting_keyword
def falsify(
    case,
    runs: int = 200,
    seed: int = 0,
    *,
    setting: Mapping[str, Any] | None = None,
    design=None,
    reference_share: float = 0.1,
    replay: str | None = None,
    form: str | None = None,
    held_share: float = 0.005,
) -> dict[str, Any]:
    """Attack the design of ``case`` (a name or a :class:`~ccbook.cases.Case`) with ``runs`` simulations.

    Parameters
    ----------
    case : str or Case
    runs : int
        Number of runs (1 … 100 000), all stepped together as arrays (runs, n).
    seed : int
        Run i draws its scenario from ``default_rng([seed, i])`` (:mod:`.scenarios`).
    setting : mapping, optional
        Values of the case's parameters (overrides of the defaults, text or values; ``params`` is the
        keyword's old name, deprecated).
    design : Design, optional
        The design to attack (default: ``case.design(setting)``).
    reference_share : float
        Share of the runs (every k-th, and every k-th aimed run: :func:`._scenarios.referenced`) also
        integrated by the RK4 reference at dt/10.
    replay : str, optional
        A run id ``"SEED:INDEX"``: run only that scenario (same ``setting`` as the report).
    form : str, optional
        The LMI form (default: the case's ``form`` parameter or its first form).
    held_share : float
        Share of the runs (every k-th, at most :data:`MAX_HELD`) of a sampled law also integrated by
        ``solve_ivp`` with the input held between the law's instants (:mod:`.held`; report ``ivp``).

    Returns
    -------
    dict
        ``case``, ``params``, ``form``, ``certified``, ``failed_hypotheses``, ``runs``, ``seed``,
        ``tolerances``, ``engine`` and ``reference`` (each: ``violations`` kind → count,
        ``integration`` kind → count of excesses that shrink with dt, ``chattering`` kind → count of
        excesses the ideal-sliding reference dismissed, ``worst`` per kind with the scenario,
        ``violating_runs`` with their ids, ``dismissed`` (the count by rule and each dismissed run with
        its rule and excesses at dt/f), ``ideal_sliding`` (the runs integrated in ideal sliding)),
        ``ivp`` for a sampled law (:func:`~ccbook.studies.falsification._held.held_report`),
        ``violations`` (all parts together), ``seconds``.

    Examples
    --------
    >>> from ccbook import falsify
    >>> report = falsify("saturation-demo", runs=6, setting={"t_final": 2.0})
    >>> report["certified"], sum(report["violations"].values())
    (True, 0)
    """
    from ccbook.cases import Case, get_case

    start_time = time.perf_counter()
    case = case if isinstance(case, Case) else get_case(case)
    p = case.parse(setting)
    seed, indices = _runs(runs, seed, replay)
    shares = {}
    for name, share in (("reference_share", reference_share), ("held_share", held_share)):
        shares[name] = as_scalar(name, share)
        if not 0.0 <= shares[name] <= 1.0:
            raise InvalidInput(name, share, "must lie in [0, 1]")
    reference_share, held_share = shares["reference_share"], shares["held_share"]
    if not hasattr(case, "falsify_model"):
        raise InvalidInput("case", case.name, "has no falsification hook (Case.falsify_model)")
    every = 0 if reference_share == 0 else max(1, int(round(min(1.0 / reference_share, 2.0**62))))
    checked = referenced(indices, every)
    if "t_final" in p and "dt" in p:  # the work the runs ask for, before the design and the draws
        steps = int(round(p["t_final"] / p["dt"]))
        check_work(indices.size, steps, 1)
        check_work(checked.size, steps, 10)
    form = case.check_form(form if form is not None else p.get("form"))
    design = design if design is not None else case.design(p, form=form)
    model = case.falsify_model(p, design)
    sc = draw(model, int(seed), indices)
    indices = sc.index
    parts, levels = {}, {}
    for label, method, rows in (
        ("engine", "euler", np.arange(indices.size)),
        ("reference", "rk4", checked),
    ):
        if rows.size == 0:
            continue
        sub = sc.take(rows)
        out = integrate(model, sub, method=method)
        ex = _excess(model, out)
        viol = _violations(ex)
        flagged = np.flatnonzero(viol["level"] | viol["state"] | viol["input"])
        verdicts = refine(model, sub, flagged, method, viol, out) if flagged.size else {}
        parts[label] = _summary(model, sub, ex, viol, verdicts, label)
        levels[label] = dict(zip(sub.index.tolist(), out.level.tolist()))
    if held_share > 0 and covers(model):
        every = max(1, int(round(min(1.0 / held_share, 2.0**62))))
        rows = np.flatnonzero((indices % every == 0) & (sc.t0 == 0.0))[:MAX_HELD]  # held starts at t = 0
        parts["ivp"] = held_report(model, sc, rows, levels)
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
            "ideal_sliding_level": IDEAL_TOL,
        },
        "violations": total,
        **parts,
        "seconds": time.perf_counter() - start_time,
    }
