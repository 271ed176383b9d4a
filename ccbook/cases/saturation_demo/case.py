"""Case ``saturation-demo`` (chapter 2): the largest invariant ellipsoid under input saturation.

The plant is the normalised linearised inverted pendulum ẍ₁ = x₁ + σ(u), i.e.

    A = [[0, 1], [1, 0]],  B = [[0], [1]],

unstable (eigenvalues ±1) and null-controllable only in the strip |x₁ + x₂| < u_max. The design
of :mod:`ccbook.methods.saturation` finds K and the ellipsoid ℰ(R) ⊂ {|x_i| ≤ x̄_i} through x0 in which
u = σ(Kx) keeps the state and brings it to the origin, although the input saturates.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.base import Case, Param
from ccbook.cases.hooks import RhsPlant
from ccbook.cases.saturation_demo.batch import saturation_model
from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design
from ccbook.methods.saturation import SaturationDesign
from ccbook.sim.batch import ellipsoid_boundary
from ccbook.sim.controllers import SampleAndHold, SaturatedLinear
from ccbook.sim.engine import metrics
from ccbook.sim.plants import LinearPlant
from ccbook.views import plotting
from ccbook.views.status import fixed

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
    bench_settings = ({"u_max": 1.0}, {"u_max": 1.2})
    bench_targets = {"cycle_ms": 100.0, "resolve_over_solver": 1.5}
    #: the plant data (:func:`ccbook.cases.custom.from_matrices` sets others on an instance)
    A, B = A, B
    #: a simulated right-hand side f(t, x, u, w) replacing ẋ = Ax + Bσ(u) (None: the linear plant)
    rhs = None

    def validate(self, params: Mapping[str, Any]) -> None:
        """x0 must lie strictly inside the state box."""
        if np.any(np.abs(params["x0"]) >= np.asarray(params["x_bar"])):
            raise InvalidInput("x0", params["x0"], "must lie strictly inside the box |x_i| < x_bar_i")

    def polytope(self, params: Mapping[str, Any]) -> Polytope:
        """The state box as a polytope {x : b x ≤ 1}."""
        return Polytope.box(params["x_bar"])

    def build_problem(self, params: Mapping[str, Any], form: str) -> SaturationDesign:
        """The compiled design of section 2.3 for this state box."""
        problem = SaturationDesign(self.A, self.B, self.polytope(params), through_x0=True)
        problem.name = self.name  # its designs carry the case's name (a custom plant's are its own)
        return problem

    def solve_problem(self, problem, params, *, form, solver) -> Design:
        """Re-solve for u_max and x0."""
        return problem.solve(params["u_max"], params["x0"], solver)

    def plant(self, params: Mapping[str, Any]):
        """The saturating linear plant (or ``rhs`` with the attribute ``n``, when set)."""
        if self.rhs is not None:
            return RhsPlant(self.rhs, self.A.shape[0], params["u_max"])
        return LinearPlant(self.A, self.B, u_max=params["u_max"])

    def controller(self, design: Design, params: Mapping[str, Any], name: str | None = None):
        """The named control law built from a design."""
        name = self.check_controller(name)
        law = SaturatedLinear(design.matrices["K"], params["u_max"])
        if name == "sample-hold":
            return SampleAndHold(law, params["h"])
        if name == "open-loop":
            return _Zero()
        return law

    def falsify_model(self, params: Mapping[str, Any], design: Design):
        """The hook of :mod:`ccbook.studies.falsification` (:mod:`ccbook.cases.saturation_demo.batch`)."""
        return saturation_model(self, params, design)

    def boundary_starts(self, design: Design, count: int) -> np.ndarray:
        """``count`` evenly spaced points on the boundary of ℰ(R), shape (count, 2) (random ones if n > 2)."""
        R = design.matrices["R"]
        if R.shape[0] != 2:
            return ellipsoid_boundary(R, np.random.default_rng(0), count)
        return Ellipsoid(R).boundary(count + 1)[:-1]

    def simulate(self, params, controller=None, design=None):
        """Run from x0 and report the command line's metrics."""
        name = self.check_controller(controller)
        design = design or self.design(params)
        traj = self.run(design, params, controller=name)
        return traj, metrics(traj, self.polytope(params), params["u_max"])

    def explore_compute(self, params):
        """The design, the run from x0 and the runs from the boundary of ℰ(R).

        The runs from the boundary are drawn only in the phase plane, where by ``_BOUNDARY_T`` they are
        within a few per cent of the box's size from the origin (at the defaults): they stop there, which
        halves their simulation time. The run from x0 is the full ``t_final``.
        """
        design = self.design(params)
        starts = self.boundary_starts(design, int(params["n_boundary"]))
        short = dict(params, t_final=min(params["t_final"], _BOUNDARY_T))
        runs = [self.run(design, short, x) for x in starts]
        return {
            "design": design,
            "x0_run": self.run(design, params),
            "runs": runs,
            "params": dict(params),
        }

    def explore_figure(self, fig, params):
        """Phase plane (ℰ(R), box, runs) on the left, the control from x0 on the right."""
        ax_phase, ax_u = fig.subplots(1, 2)
        box = self.polytope(params)
        plotting.plot_polytope(ax_phase, box, label="state box")
        artists = {"axes": (ax_phase, ax_u), "ellipse": None, "runs": [], "x0": None, "u": None}
        ax_phase.set_title("safe set ℰ(R) and runs from its boundary")
        ax_u.set_title("control from x0")
        return artists

    def explore_render(self, artists, result) -> str:
        """Update the drawing in place; returns the status line."""
        ax_phase, ax_u = artists["axes"]
        design, params = result["design"], result["params"]
        safe = Ellipsoid(design.matrices["R"])
        box = self.polytope(params)
        artists["ellipse"] = plotting.plot_ellipsoid(ax_phase, safe, artists=artists["ellipse"], label="ℰ(R)")
        runs = result["runs"]
        while len(artists["runs"]) < len(runs):
            artists["runs"].append(
                plotting.plot_phase(ax_phase, runs[len(artists["runs"])], polytope=box, lw=0.8)
            )
        for art, traj in zip(artists["runs"], runs):
            plotting.plot_phase(ax_phase, traj, polytope=box, artists=art)
        for art in artists["runs"][len(runs) :]:
            for line in art.values():
                line.set_data([], [])
        x0_run = result["x0_run"]
        artists["x0"] = plotting.plot_phase(ax_phase, x0_run, polytope=box, artists=artists["x0"], color="k")
        u = x0_run.u[:, 0]
        artists["u"] = plotting.plot_control(ax_u, x0_run.t, u, u_max=params["u_max"], artists=artists["u"])
        ax_u.relim()
        ax_u.autoscale_view()
        ax_phase.relim()
        ax_phase.autoscale_view()
        K = design.matrices["K"][0]
        return (
            f"K = {fixed(K, 3)}, area of ℰ(R) = {design.scalars['volume']:.3f}, "
            f"x0ᵀRx0 = {design.checks['x0_in_safe_set'].value:.3f}"
        )

    def figures(self, params=None):
        """The thesis's Figure 3 (a barrier Lyapunov function, over this case's ℰ(R)) and the case's own."""
        params = self.parse(params)
        result = self.explore_compute(params)
        design = result["design"]
        fig, axes = plotting.new_figure(1, 2, figsize=(8.4, 3.6), layout="constrained")
        plotting.plot_barrier(axes[0], axes[1], Ellipsoid(design.matrices["R"]))
        out = {"fig03_blf": fig}
        fig = plotting.agg_figure(figsize=self.explore_figsize, layout="constrained")
        arts = self.explore_figure(fig, params)
        self.explore_render(arts, result)
        out["saturation_demo_explore"] = fig
        fig, ax = plotting.new_figure()
        for name, style in (("saturated", {}), ("sample-hold", {"ls": "--"})):
            traj = self.run(design, params, controller=name)
            plotting.plot_control(
                ax, traj.t, traj.u[:, 0], u_max=params["u_max"], label=f"u ({name})", **style
            )
        ax.legend()
        out["saturation_demo_control"] = fig
        return out
