"""Is an excess integration error, chattering, or a violation? The harness's refinement rule.

A flagged run (its level, constraint or input above 1 + tolerance) is examined in three stages, each
on the runs the stage before did not dismiss, each bounded:

1. **dt/2, dt/4** (at most :data:`MAX_REFINED` runs): the run is repeated at dt/2 and dt/4 (the law's
   step too). An excess e(dt) with e(dt/2) ≤ e(dt), e(dt/4) ≤ ``SHRINK`` · e(dt) and a first-order
   Richardson limit 2e(dt/4) − e(dt/2) ≤ ``LIMIT`` · e(dt) (the excess as dt → 0, if it is O(dt)) is
   **integration** error.
2. **dt/8, dt/16** (at most :data:`MAX_FURTHER` runs): the same test on e(dt/4), e(dt/8), e(dt/16),
   with the Richardson limit 2e(dt/16) − e(dt/8) ≤ ``LIMIT`` · e(dt) and e(dt/4) ≤ e(dt).
3. **ideal sliding** (the discontinuous ISM law (14) only, level and constraint only, an excess with
   e(dt/16) < e(dt) only, at most :data:`MAX_IDEAL` runs): the run is integrated in ideal sliding,
   s ≡ 0 with the equivalent control, by ``solve_ivp`` at rtol 1e-10 (:mod:`.sliding`). An excess of a
   run whose ideal sliding motion exists all along (|u_eq| ≤ ρ, the actuator
   reaches it) and stays within 1 + :data:`IDEAL_TOL` is **chattering** of the fixed-step law.

Everything else is a violation (also a run beyond a cap, or one whose ideal-sliding integration ran
out of its budget). When only the level is exceeded, the refined runs stop 0.5 s after the latest
peak of xᵀRx at dt among them (all measured on that same horizon, so the largest excess is in it);
the ideal-sliding run of a row stops 0.5 s after its own peak.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ccbook.studies.falsification._runner import Outcome, integrate
from ccbook.studies.falsification._sliding import ideal_sliding, sliding_law

__all__ = ["refine", "Verdict", "SHRINK", "LIMIT", "IDEAL_TOL", "MAX_REFINED", "MAX_FURTHER", "MAX_IDEAL"]

SHRINK = 0.5
LIMIT = 0.05
IDEAL_TOL = 1e-7
MAX_REFINED = 2000
MAX_FURTHER = 200
MAX_IDEAL = 20
FACTORS = (1, 2, 4, 8, 16)
RULES = ("dt/2, dt/4", "dt/8, dt/16", "ideal sliding")
_KINDS = ("level", "state", "input")
_SLIDING_KINDS = ("level", "state")


@dataclass
class Verdict:
    """The refinement of one kind of excess.

    Its flagged ``rows``, their excesses ``values`` (rows, 5) at dt/1 … dt/16 (NaN: not run), the rule
    that dismissed each row (``""``: kept as a violation) and, by row, the ideal-sliding runs.
    """

    rows: np.ndarray
    values: np.ndarray
    rule: np.ndarray
    ideal: dict = field(default_factory=dict)

    def dismissed(self, rule: str | None = None) -> np.ndarray:
        """Whether each row was dismissed (by ``rule``, or by any)."""
        return self.rule != "" if rule is None else self.rule == rule


def _shrinks(e1, e2, e4, first):
    return (e2 <= np.maximum(e1, 0.0) + 1e-12) & (e4 <= SHRINK * e1) & (2.0 * e4 - e2 <= LIMIT * first)


def _excesses(model, sc, rows, method, factors, horizon) -> dict[str, np.ndarray]:
    """The excess of each kind (rows, len(factors)) of ``rows`` at dt/f for f in ``factors``."""
    sub = sc.take(rows)
    outs = [integrate(model, sub, model.dt / f, method=method, t_final=horizon) for f in factors]
    ex = {k: [] for k in _KINDS}
    for out in outs:
        for kind, value in zip(_KINDS, (out.level, out.constraint, out.input)):
            ex[kind].append(value - 1.0)
    return {k: np.column_stack(v) for k, v in ex.items()}


def _horizon(model, out: Outcome, rows, viol) -> float | None:
    if viol["state"][rows].any() or viol["input"][rows].any():
        return None
    return min(model.t_final, float(out.peak[rows].max()) + 0.5)


def refine(model, sc, flagged, method, viol, out: Outcome) -> dict[str, Verdict]:
    """The verdict (module notes) on each flagged row of ``sc`` for the level, constraint and input.

    Parameters
    ----------
    model : BatchModel
    sc : Scenarios
        The runs of this part of the report; ``out`` what they reached at dt by ``method``.
    flagged : ndarray of int
        The rows with an excess of level, constraint or input; ``viol`` kind → (runs,) bool.

    Returns
    -------
    dict
        kind → :class:`Verdict`.
    """
    rows = flagged[:MAX_REFINED]
    values = np.full((rows.size, len(FACTORS), len(_KINDS)), np.nan)
    first = _excesses(model, sc, rows, method, FACTORS[:3], _horizon(model, out, rows, viol))
    for i, kind in enumerate(_KINDS):
        values[:, :3, i] = first[kind]
    ok = np.column_stack([_shrinks(*first[k].T, first[k][:, 0]) for k in _KINDS])
    rule = np.where(ok, RULES[0], "").astype(object)
    need = (~ok) & np.column_stack([viol[k][rows] for k in _KINDS])
    need &= values[:, 2, :] <= values[:, 0, :]  # stage 2 asks e(dt/4) ≤ e(dt): the others cannot pass
    rest = np.flatnonzero(need.any(axis=1))[:MAX_FURTHER]
    if rest.size:
        more = _excesses(model, sc, rows[rest], method, FACTORS[3:], _horizon(model, out, rows[rest], viol))
        for i, kind in enumerate(_KINDS):
            values[rest, 3:, i] = more[kind]
            e1, e4, e8, e16 = values[rest, 0, i], values[rest, 2, i], values[rest, 3, i], values[rest, 4, i]
            good = _shrinks(e4, e8, e16, e1) & (e4 <= e1) & need[rest, i]
            rule[rest[good], i] = RULES[1]
    verdicts = {k: Verdict(rows, values[:, :, i], rule[:, i]) for i, k in enumerate(_KINDS)}
    _sliding(model, sc, out, viol, verdicts)
    return verdicts


def _sliding(model, sc, out, viol, verdicts) -> None:
    """Stage 3 (module notes) on the rows still kept for the level or the constraint."""
    law = sliding_law(model)
    if law is None:
        return
    rows = verdicts["level"].rows
    kept = np.zeros(rows.size, bool)
    for kind in _SLIDING_KINDS:  # only an excess that shrinks with dt can be chattering
        v = verdicts[kind]
        kept |= (
            viol[kind][rows] & ~v.dismissed() & (np.nan_to_num(v.values[:, 4], nan=np.inf) < v.values[:, 0])
        )
    for i in np.flatnonzero(kept)[:MAX_IDEAL]:
        r = int(rows[i])
        horizon = model.t_final if viol["state"][r] else min(model.t_final, float(out.peak[r]) + 0.5)
        run = ideal_sliding(model, law, sc, r, horizon)
        for kind, reached in zip(_SLIDING_KINDS, (run.level, run.constraint)):
            v = verdicts[kind]
            v.ideal[r] = run.report()
            e = v.values[i]
            smaller = np.isfinite(e[4]) and e[4] < e[0]
            if viol[kind][r] and v.rule[i] == "" and run.exists and reached <= 1.0 + IDEAL_TOL and smaller:
                v.rule[i] = RULES[2]
