"""The first stage of the ip-example panel: the previous design judged at the new setting, with numpy.

A slider move changes the sampled predictor (35) (h, u_max, the disturbance bounds) and so the
certified design's program; its solve takes most of a move. The design drawn before the move can be
judged at the new setting at once, without any solve: every hypothesis of its certificate is a closed
form in the matrices X1, K0, K1, K2, S1 and the new predictor (:func:`invariance_checks`: the exact worst
case of V(ẑ₊) over ℛ on every affine piece, ℛ in 𝒳 at and between the samples, |û| ≤ u_max on ℛ, the
predictor's sign conditions) plus the hand-over of the switched law from z0 (:func:`handover_checks`,
which steps the MPC phase). When all of them hold, the old design *is* certified at the new setting
(the same theorem, every hypothesis checked at the new data); it is not the design the new setting's
program returns, and the panel says so. When one fails, the picture of the old design's run at the
new setting is shown as "certifying…" until the new setting's own design arrives.

The run is drawn before the checks (:func:`recheck_stages`): the picture needs the MPC inputs of the
hand-over phase, not its verdict, and the checks (closed forms and the hand-over's inter-sample
bounds, the MPC inputs replayed) follow in a second stage.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import replace

from ccbook.lmi._record import Design
from ccbook.methods.interval._certificate import invariance_checks
from ccbook.methods.interval._handover import handover_checks
from ccbook.methods.interval._safe_set import interval_faces

__all__ = ["recheck", "recheck_stages"]


def recheck_stages(case, design: Design, designed_at, setting) -> Iterator[dict]:
    """The old ``design`` (solved at ``designed_at``) at ``setting``: its run drawn, then its re-check.

    Parameters
    ----------
    case : IpExample
    design : Design
        A certified-form design of the case, solved at ``designed_at``.
    designed_at, setting : Setting
        The setting the design was solved at and the one it is judged at (both parsed).

    Yields
    ------
    dict
        Twice what :meth:`IpExample.compute` returns (``design``, ``setting``, ``box``, ``traj``,
        ``log``, ``inclusion_violations``) with ``state`` and ``designed_at``. First the run of the old
        design's switched law at ``setting`` (its MPC inputs solved for the run), with a record that
        carries no check yet and ``state`` ``"certifying"``; then the same run with the record of the
        re-check (:func:`recheck`). The re-check steps the same law, so its hand-over replays the run's
        MPC inputs (the controller measures nothing: a law from z0 needs the same inputs).
    """
    start = time.perf_counter()
    sampled = case.sampled(setting)
    law = case.controller(design, setting, "switched", sampled=sampled)
    params = {"h": setting["h"], "z0": tuple(float(v) for v in law.z0)}
    unchecked = Design(
        design.name,
        design.form,
        design.matrices,
        scalars={"rho": design.scalars["rho"]},
        solver="numpy re-check",
        status="re-checking",
        solve_time=time.perf_counter() - start,
        params=params,
    )
    drawing = case._drawing(unchecked, setting, law)
    drawing.update(state="certifying", designed_at=designed_at)
    unchecked = replace(unchecked, solve_time=time.perf_counter() - start)
    yield {**drawing, "design": unchecked}
    faces = interval_faces(case.polytope(setting))
    checks, facts = invariance_checks(sampled, design.matrices, faces=faces, level=design.scalars["rho"])
    handover, hand_facts = handover_checks(law, faces, case.handover_steps)
    record = replace(
        unchecked,
        scalars={**unchecked.scalars, **facts, **hand_facts},
        status="re-checked",
        solve_time=time.perf_counter() - start,
        checks={**checks, **handover},
    )
    holds = all(c.passed for c in record.checks.values())
    yield {**drawing, "design": record, "state": "certified" if holds else "certifying"}


def recheck(case, design: Design, designed_at, setting) -> dict:
    """The old ``design`` (solved at ``designed_at``) re-checked at ``setting``, with the run drawn there.

    The parameters are those of :func:`recheck_stages`.

    Returns
    -------
    dict
        The last stage of :func:`recheck_stages`: what :meth:`IpExample.compute` returns (``design``:
        the re-checked record, ``setting``, ``box``, ``traj``, ``log``, ``inclusion_violations``) and
        ``state`` (``"certified"`` when every check holds at ``setting``, else ``"certifying"``) and
        ``designed_at``. The record carries the old matrices, the checks at ``setting`` and no LMI
        margins (no LMI was solved at ``setting``), so its ``certified`` is False whatever the checks
        say: ``state`` is the re-check's verdict.
    """
    *_, last = recheck_stages(case, design, designed_at, setting)
    return last
