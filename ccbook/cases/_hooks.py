"""What the falsification hooks of the cases share: the certified-loop record and the ISM law.

``Case.falsify_model(setting, design)`` returns a :class:`~ccbook.loops._model.BatchModel` (see the
:class:`ccbook.cases._base.Case` docstring for the hook): the case's own plant and law kernels, the
monitor of its certificate, where runs may start and the disturbance's bounds. Each case's ``batch``
module builds it, most of them with :func:`certified_model` (ℰ(R), the constraints, |u| ≤ u_max, the
step and horizon) and the ISM law :func:`ism_law`. :class:`RhsPlant` is a user's right-hand side as a
simulation plant (stepped in plain Python by the harness).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel, ellipsoid_boundary
from ccbook.loops._monitors import ellipsoid_monitor
from ccbook.methods.ism._law import IsmController, design_law

__all__ = ["RhsPlant", "ism_law", "certified_model"]


class RhsPlant:
    """A user's right-hand side ``f(t, x, u, w)`` as a simulation plant (the plant protocol: ``n``).

    With ``u_max`` the input is saturated, |u_j| ≤ u_max, before f sees it (as in :class:`LinearPlant`).
    """

    def __init__(self, f, n: int, u_max: float | None = None):
        self.f, self.n, self.u_max = f, int(n), u_max

    def __call__(self, t, x, u, w) -> tuple:
        """f(t, x, σ(u), w) as a tuple of floats."""
        m = self.u_max
        if m is not None:
            u = tuple(m if v > m else (-m if v < -m else v) for v in u)
        return tuple(float(v) for v in self.f(t, x, u, w))


def ism_law(case, setting: Mapping[str, Any], design: Design):
    """``law(step)``: a fresh law (14) of an ISM design, its integral accumulated with ``step``."""
    d = case.problem(setting, design.form)
    mode = setting["controller"] if setting["controller"].startswith("ism") else "ism"

    def law(step):
        return design_law(IsmController, d, design, r=setting["r"], dt=step, mode=mode, tau=setting["tau"])

    return law


def certified_model(
    case, setting: Mapping[str, Any], design: Design, *, plants, law, D, w_max, x0="z0", **fields
) -> BatchModel:
    """The :class:`BatchModel` of a case's certified loop ℰ(R), b x ≤ 1, |u| ≤ u_max, with w through D.

    ℰ(R) of ``design`` (runs start on its boundary), the case's faces b x ≤ 1, |u| ≤ u_max, the engine
    step, the horizon and the setting come from ``case`` and ``setting``; ``x0`` names the
    initial-state parameter; ``plants`` and ``law`` are the loop's kernels, ``D`` (n, q) and ``w_max``
    how and how much w enters (``fields``: ``thetas``, ...).
    """
    R = design.matrices["R"]
    b = case.polytope(setting).b
    u_max = np.array([setting["u_max"]])
    return BatchModel(
        name=case.name,
        x0=np.asarray(setting[x0], float),
        starts=lambda rng, count: ellipsoid_boundary(R, rng, count),
        b=b,
        plants=tuple(plants),
        law=law,
        monitor=ellipsoid_monitor(R, b, u_max, D),
        w_bound=np.full(np.shape(D)[1], float(w_max)),
        dt=setting["dt"],
        t_final=setting["t_final"],
        setting=dict(setting),
        **fields,
    )
