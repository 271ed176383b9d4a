"""Case ``saturation-demo`` (chapter 2): the largest invariant ellipsoid under input saturation.

The plant is the normalised linearised inverted pendulum ẍ₁ = x₁ + σ(u), i.e.

    A = [[0, 1], [1, 0]],  B = [[0], [1]],

unstable (eigenvalues ±1) and null-controllable only in the strip |x₁ + x₂| < u_max. The design
of :mod:`ccbook.methods._saturation` finds K and the ellipsoid ℰ(R) ⊂ {|x_i| ≤ x̄_i} through x0 in which
u = σ(Kx) keeps the state and brings it to the origin, although the input saturates.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._base import Case, Param
from ccbook.cases._hooks import RhsPlant
from ccbook.cases.saturation_demo import _view as view
from ccbook.cases.saturation_demo._batch import saturation_model
from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.loops._model import ellipsoid_boundary
from ccbook.methods._saturation import SaturationProblem
from ccbook.sim._controllers import SampleAndHold, SaturatedLinear
from ccbook.sim._engine import metrics
from ccbook.sim.plants import LinearPlant

__all__ = ["SaturationDemo", "A", "B"]

A = np.array([[0.0, 1.0], [1.0, 0.0]])
_BOUNDARY_T = 5.0  # [s] length of the Explore panel's runs from the boundary of ℰ(R)
B = np.array([[0.0], [1.0]])


class _Zero:
    """u = 0: the open loop."""

    def reset(self) -> None:
        """Nothing is held."""

    def __call__(self, t, x):
        return (0.0,)


class SaturationDemo(Case):
    """Invariant ellipsoid of ẋ = Ax + Bσ(Kx) for the normalised inverted pendulum."""

    name = "saturation-demo"
    chapter = 2
    view = view
    title = "Largest invariant ellipsoid of a saturated linear system (Lemma 3 with G0)"
    params = (
        Param("u_max", 1.0, "actuator limit |u| ≤ u_max", low=0.0, high=1e4, slider=(0.3, 3.0, 0.05)),
        Param("x0", (0.5, 0.0), "initial state; the safe set must contain it"),
        Param("x_bar", (2.0, 2.0), "state box |x_i| ≤ x̄_i", low=1e-3, closed=True, high=50.0),
        Param("t_final", 10.0, "simulated time [s]", low=0.0),
        Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.1),
        Param("h", 0.1, "sampling period of the sample-hold controller [s]", low=0.0),
        Param("n_boundary", 6, "number of runs started on the boundary of ℰ(R)", low=0.0, high=65.0),
    )
    controllers = ("saturated", "sample-hold", "open-loop")
    forms = ("classical",)
    #: the plant data (:func:`ccbook.cases.custom.from_matrices` sets others on an instance)
    A, B = A, B
    #: a simulated right-hand side f(t, x, u, w) replacing ẋ = Ax + Bσ(u) (None: the linear plant)
    rhs = None

    def validate(self, values: Mapping[str, Any]) -> None:
        """x0 must lie strictly inside the state box."""
        if np.any(np.abs(values["x0"]) >= np.asarray(values["x_bar"])):
            raise InvalidInput("x0", values["x0"], "must lie strictly inside the box |x_i| < x_bar_i")

    def polytope(self, setting: Mapping[str, Any]) -> Polytope:
        """The state box as a polytope {x : b x ≤ 1}."""
        return Polytope.box(setting["x_bar"])

    def build_problem(self, setting: Mapping[str, Any], form: str) -> SaturationProblem:
        """The compiled design of section 2.3 for this state box."""
        problem = SaturationProblem(self.A, self.B, self.polytope(setting), through_x0=True)
        problem.name = self.name  # its designs carry the case's name (a custom plant's are its own)
        return problem

    def solve_problem(self, problem, setting, *, form, solver) -> Design:
        """Re-solve for u_max and x0."""
        return problem.solve(setting["u_max"], setting["x0"], solver)

    def plant(self, setting: Mapping[str, Any]):
        """The saturating linear plant (or ``rhs`` with the attribute ``n``, when set)."""
        if self.rhs is not None:
            return RhsPlant(self.rhs, self.A.shape[0], setting["u_max"])
        return LinearPlant(self.A, self.B, u_max=setting["u_max"])

    def _controller(self, design: Design, setting: Mapping[str, Any], name: str | None = None):
        """The named control law built from a design."""
        name = self.check_controller(name)
        law = SaturatedLinear(design.matrices["K"], setting["u_max"])
        if name == "sample-hold":
            return SampleAndHold(law, setting["h"])
        if name == "open-loop":
            return _Zero()
        return law

    def _batch_model(self, setting, design):
        """The falsification hook (:mod:`ccbook.cases.saturation_demo._batch`)."""
        return saturation_model(self, setting, design)

    def boundary_starts(self, design: Design, count: int) -> np.ndarray:
        """``count`` evenly spaced points on the boundary of ℰ(R), shape (count, 2) (random ones if n > 2)."""
        R = design.matrices["R"]
        if R.shape[0] != 2:
            return ellipsoid_boundary(R, np.random.default_rng(0), count)
        return Ellipsoid(R).boundary(count + 1)[:-1]

    def _simulate(self, design, setting, controller):
        """Run from x0 and report the command line's metrics."""
        traj = self._run(design, setting, controller=controller)
        return traj, metrics(traj, self.polytope(setting), setting["u_max"])

    def compute(self, setting) -> dict:
        """The design, the run from x0 and the runs from the boundary of ℰ(R).

        The runs from the boundary are drawn only in the phase plane, where by ``_BOUNDARY_T`` they are
        within a few per cent of the box's size from the origin (at the defaults): they stop there, which
        halves their simulation time. The run from x0 is the full ``t_final``.
        """
        design = self.design(setting)
        starts = self.boundary_starts(design, int(setting["n_boundary"]))
        short = self.parse(dict(setting, t_final=min(setting["t_final"], _BOUNDARY_T)))
        runs = [self._run(design, short, x) for x in starts]
        return {
            "design": design,
            "setting": setting,
            "box": self.polytope(setting),
            "x0_run": self._run(design, setting),
            "runs": runs,
        }

    def figure_data(self, setting) -> dict:
        """:meth:`compute`'s data and ``controls``: the runs of the saturated and the sample-hold law."""
        data = self.compute(setting)
        controls = {
            name: self._run(data["design"], setting, controller=name) for name in ("saturated", "sample-hold")
        }
        return dict(data, controls=controls)

    def _figures(self, data) -> dict:
        return view.figures(data, self.explore_figsize)
