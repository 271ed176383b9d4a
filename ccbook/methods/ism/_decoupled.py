"""Chapter-3 designs for decoupled subsystems, gathered into one certificate (chapter 6).

When the inputs of a plant act on separate subsystems (the OMR's (93): one per axis) and the
coupling between them is treated as a matched perturbation, each subsystem gets its own
:class:`ccbook.methods.ism._theorem1.Theorem1Problem`. The closed loop is certified only if every
subsystem's design is, *and* the coupling stays within the perturbation bound each design assumed
— a hypothesis about the other subsystems' safe sets, checked by the caller and passed in here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Check, Design

__all__ = ["combine", "part", "coordinate_bound"]


def coordinate_bound(design: Design, index: int) -> float:
    """Max |z_index| over the safe set ℰ(R) of ``design``: √((R⁻¹)_ii)."""
    R = design.matrices["R"]
    if not 0 <= index < R.shape[0]:
        raise InvalidInput("index", index, f"must lie in 0..{R.shape[0] - 1}")
    return float(Ellipsoid(R).support(np.eye(R.shape[0])[index]))


def combine(
    name: str,
    form: str,
    designs: Mapping[str, Design],
    *,
    checks: Mapping[str, Check] | None = None,
    params: Mapping | None = None,
) -> Design:
    """One :class:`Design` from per-subsystem designs (and the coupling hypotheses).

    Parameters
    ----------
    name, form : str
    designs : mapping of group → Design
        E.g. ``{"xy": …, "theta": …}``; a matrix ``K`` of group ``xy`` becomes ``K_xy``, an LMI
        ``(23a)`` becomes ``xy: (23a)``, a check ``(20)`` becomes ``xy: (20)``.
    checks : mapping of str → Check, optional
        Hypotheses that involve several subsystems (e.g. a coupling bound), kept under their names.
    params : mapping, optional

    Returns
    -------
    Design
        ``feasible`` when every group's LMIs pass; ``certified`` when, in addition, every group's
        checks and every coupling check hold.
    """
    if not designs:
        raise InvalidInput("designs", designs, "needs at least one subsystem design")
    mats, scalars, margins, out_checks = {}, {}, {}, {}
    for group, design in designs.items():
        mats.update({f"{key}_{group}": value for key, value in design.matrices.items()})
        scalars.update({f"{key}_{group}": value for key, value in design.scalars.items()})
        for key, m in design.margins.items():
            margins[f"{group}: {key}"] = replace(m, name=f"{group}: {m.name}")
        for key, c in design.checks.items():
            out_checks[f"{group}: {key}"] = replace(c, name=f"{group}: {c.name}")
    for key, check in (checks or {}).items():
        out_checks[key] = check
    parts = list(designs.values())
    return Design(
        name=name,
        form=form,
        matrices=mats,
        scalars=scalars,
        solver=parts[0].solver,
        status=", ".join(sorted({d.status for d in parts})),
        solve_time=sum(d.solve_time for d in parts),
        margins=margins,
        checks=out_checks,
        params=dict(params or {}),
    )


def part(design: Design, group: str) -> Design:
    """The matrices and scalars of one group of a :func:`combine`-d design (``K_xy`` → ``K``)."""
    suffix = f"_{group}"

    def strip(mapping):
        return {k[: -len(suffix)]: v for k, v in mapping.items() if k.endswith(suffix)}

    return Design(
        name=design.name, form=design.form, matrices=strip(design.matrices), scalars=strip(design.scalars)
    )
