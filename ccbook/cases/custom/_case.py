"""The case classes behind :func:`ccbook.cases.custom.from_matrices`: the thesis's own, new plant data.

Each class is the thesis's case class for the method with the plant-specific parts replaced: the
plant data are instance attributes set by ``from_matrices`` (see :mod:`ccbook.cases.custom._matrices`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ccbook.cases._base import Param
from ccbook.cases._hooks import RhsPlant
from ccbook.cases.custom._batch import linear_ism_model
from ccbook.cases.et_example._case import EtExample
from ccbook.cases.pendulum._case import PendulumCase
from ccbook.cases.saturation_demo._case import SaturationDemo
from ccbook.errors import InvalidInput
from ccbook.methods.ism._law import extended_system
from ccbook.methods.ism._theorem1 import Theorem1Problem
from ccbook.sim.plants import LinearPlant

__all__ = ["CustomSaturation", "CustomIsm", "CustomSampled", "Vertex", "case_params"]


def _scaled(param: Param, default) -> Param:
    """``param`` with a new default; its slider range scaled by default / old default (kept if 0)."""
    slider = param.slider
    if slider is not None and isinstance(default, float) and default > 0 and param.default:
        f = default / float(param.default)
        slider = tuple(float(f"{v * f:.3g}") for v in slider)
    return replace(param, default=default, slider=slider)


def case_params(base, values: dict, drop=()) -> tuple[Param, ...]:
    """The parameters of ``base`` without ``drop``, the defaults in ``values`` validated and set.

    A vector default of a new length (x0 of a plant with n ≠ 2) sets the parameter's length.
    """
    out = []
    for p in base:
        if p.name in drop:
            continue
        if p.name in values:
            value = values[p.name]
            if p.kind == "vector" and isinstance(value, tuple) and len(value) != len(p.default):
                p = replace(p, default=value)
            p = _scaled(p, p.convert(value))
        out.append(p)
    return tuple(out)


class Vertex:
    """The LPV description of a linear plant: one vertex, A itself, on every box."""

    def __init__(self, A):
        self.A = A

    def __call__(self, box):
        """The description on ``box``: the same single vertex."""
        return self

    def vertex_systems(self):
        """[A]."""
        return [self.A]


class _IsmPlant:
    """z = (x, x_r): ẋ = rhs(t, x, σ(u), w), ẋ_r = r − Cx (the plant of (12) around the reader's f)."""

    def __init__(self, C, r, u_max, rhs, n):
        self.x = RhsPlant(rhs, n, u_max)
        self.C, self.r, self.nx = C, float(r), n
        self.n = n + C.shape[0]

    def __call__(self, t, z, u, w) -> tuple:
        x = z[: self.nx]
        return (*self.x(t, x, u, w), *(self.r - float(c @ x) for c in self.C))


def ism_plant(A, B, C, D, *, r, u_max, rhs=None):
    """The plant of (12): ż = Āz + B̄σ(u) + D̄w + Fr (linear), or the reader's ``rhs`` with ẋ_r = r − Cx."""
    if rhs is not None:
        return _IsmPlant(C, r, u_max, rhs, A.shape[0])
    Abar, Bbar, F = extended_system(A, B, C)
    Dbar = np.vstack([D, np.zeros((C.shape[0], D.shape[1]))])
    return LinearPlant(Abar, Bbar, Dbar, u_max=u_max, c=F[:, 0] * float(r))


class CustomSaturation(SaturationDemo):
    """Chapter 2 on a plant of your own (:func:`from_matrices`)."""

    chapter, title = 2, "Largest invariant ellipsoid of your saturated linear plant (section 2.3)"


class CustomIsm(PendulumCase):
    """Chapter 3 (Theorem 1) on a linear plant of your own (:func:`from_matrices`)."""

    chapter, title = 3, "ISM + attractive ellipsoids on your linear plant (Theorem 1)"
    forms = ("valid",)
    rhs = None

    def plant(self, setting):
        """The plant of (12) with the integral state (linear unless ``rhs`` is set)."""
        return ism_plant(self.A, self.B, self.C, self.D, r=setting["r"], u_max=setting["u_max"], rhs=self.rhs)

    def validate(self, values) -> None:
        """z(0) inside the box and |r| below the output's bound |C| x̄."""
        if np.any(np.abs(values["z0"]) >= np.asarray(values["x_bar"])):
            raise InvalidInput("z0", values["z0"], "must lie inside the constraints |z_i| < x_bar_i")
        y_bar = float(np.abs(self.C[0]) @ np.asarray(values["x_bar"][: self.A.shape[0]]))
        if abs(values["r"]) >= y_bar:
            raise InvalidInput("r", values["r"], f"must lie inside the output's range |r| < {y_bar:.4g}")

    def delta_bar(self, setting) -> float:
        """No parametric uncertainty: δ̄ = 0."""
        return 0.0

    def remainder(self, setting, uncertain: bool = True) -> float:
        """A linear plant has no linearisation error."""
        return 0.0

    def problem_key(self, setting) -> tuple:
        """The structural choices: G, stages, the z0 constraint, the box and ε."""
        keys = ("G", "two_stage", "through_z0", "w_weight")
        return (*(setting[k] for k in keys), tuple(setting["x_bar"]))

    def build_problem(self, setting, form: str) -> Theorem1Problem:
        """The compiled Theorem 1 design of (A, B, C) with w entering through D."""
        return Theorem1Problem(
            self.A,
            self.B,
            self.C,
            polytope=self.polytope(setting),
            G=setting["G"],
            form=form,
            through_z0=setting["through_z0"],
            two_stage=setting["two_stage"],
            name=self.name,
            D=np.vstack([self.D, np.zeros((self.C.shape[0], self.D.shape[1]))]),
            disturbance_weight=setting["w_weight"],
        )

    def _batch_model(self, setting, design):
        """The falsification hook (:func:`ccbook.cases.custom._batch.linear_ism_model`)."""
        return linear_ism_model(self, setting, design, D=self.D, C=self.C)


class CustomSampled(EtExample):
    """Chapter 5 (Lemmas 7–9, the switched law (68)) on a linear plant of your own (:func:`from_matrices`).

    Its falsification hook is et-example's (:func:`ccbook.cases.et_example._batch.et_model`), on this
    plant: compiled for the linear plant, in plain Python for the reader's f.
    """

    chapter, title = 5, "Event-triggered and periodic sampled control of your linear plant (Lemmas 7-9)"
    forms = ("valid",)
    rhs = None

    def plant(self, setting):
        """ẋ = Ax + Bu + Dw (or ``rhs``); the laws saturate u themselves."""
        pl = self.chain_plant
        if self.rhs is not None:
            return RhsPlant(self.rhs, pl.A0.shape[0], setting["u_max"])
        return LinearPlant(self.A, pl.B, pl.D)
