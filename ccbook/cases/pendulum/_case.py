"""Case ``pendulum`` (chapter 3, section 3.4): ISM + attractive-ellipsoid regulation of (26).

The design acts on the linearization of (26) as printed at x = 0 (the hanging position: the thesis calls
it the upright equilibrium, but −(mgl/2J) sin x1 gives eigenvalues ±2.63j), A = [[0, 1], [−mgl/2J, 0]],
B = [[0], [1/J]], C = [1, 0], with the matched uncertainty Δ = [[0, 0], [−δ_p, 0]] = E Δ_c F_u. The
simulations use the nonlinear pendulum.

Matched perturbation bound. In (26b) w enters ẋ2 directly, i.e. through D = (0, 1)ᵀ = B·J, so in
the input units of (10a) it is J·w; the linearization error (mgl/2)(x1 − sin x1) is matched too and
bounded on |x1| ≤ x̄1 by (mgl/2)(x̄1 − sin x̄1). The valid form uses w̄_u = ‖(GB̄)⁻¹GD‖ w̄ + that bound
(J|d2| w̄ + ... for D = (d1, d2)); the thesis form uses w̄ itself (its printed u_Imax = 4.1761 =
α + w̄ + δ̄‖G‖‖z(0)‖/‖GB̄‖ with w̄ = 4). The uncertain part −δ_p sin x1 leaves J|δ_p|(x̄1 − sin x̄1) beyond
the δ̄‖z‖ term; the hypothesis ``matched_bound`` checks, in both forms and for the D in use, that the
whole matched perturbation stays below w̄ + α of ρ (Lemma 4 then holds with a smaller α > 0). The
unmatched part ΓD w = (d1 w, 0, 0) enters the valid LMIs as a bounded input.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from ccbook.cases._base import Case, Param
from ccbook.cases.pendulum import _view as view
from ccbook.cases.pendulum._batch import pendulum_model
from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._record import Design
from ccbook.methods.ism._law import IsmController, design_law
from ccbook.methods.ism._theorem1 import SPLITS, Theorem1Problem
from ccbook.sim._disturbances import Sinusoid
from ccbook.sim._engine import metrics
from ccbook.sim.plants import Pendulum as PendulumPlant
from ccbook.thesis.ch3 import PENDULUM

__all__ = ["PendulumCase"]


class PendulumCase(Case):
    """The perturbed pendulum of section 3.4 under the controller (14)."""

    name = "pendulum"
    chapter = 3
    view = view
    title = "ISM + attractive ellipsoids: output regulation of the perturbed pendulum (section 3.4)"
    forms = ("valid", "thesis")
    controllers = ("ism", "ism-continuous", "linear")
    params = (
        Param("u_max", 6.0, "actuator limit |u| ≤ u_max [N m]", low=0.0, high=1e4, slider=(2.0, 10.0, 0.1)),
        Param(
            "w_bar",
            4.0,
            "design bound |w| ≤ w̄ of the disturbance in (26b)",
            low=0.0,
            closed=True,
            slider=(0.0, 8.0, 0.1),
        ),
        Param("w_amp", 2.0, "applied disturbance w = w_amp sin(w_omega t) + w_bias", slider=(0.0, 4.0, 0.1)),
        Param("w_bias", 2.0, "bias of the applied disturbance", slider=(-4.0, 4.0, 0.1)),
        Param("w_omega", 2.0, "frequency of the applied disturbance [rad/s]", low=0.0, closed=True),
        Param(
            "delta_p",
            0.1734,
            "uncertainty δ_p (design bound δ̄ = |δ_p|, applied in the plant)",
            slider=(-0.5, 0.5, 0.01),
        ),
        Param("r", math.pi / 18, "reference for x1 [rad]", slider=(-0.6, 0.6, 0.01)),
        Param("alpha", 0.1, "ISM convergence margin α of (19)", low=0.0, slider=(0.01, 1.0, 0.01)),
        Param("gamma", 50.0, "γ of (23a) (fixed: it multiplies X1)", low=0.0, slider=(1.0, 100.0, 1.0)),
        Param(
            "tau",
            0.02,
            "τ of the continuous ISM (25)",
            low=0.0,
            slider=(0.002, 0.2, 0.002),
            active_when=("controller", ("ism-continuous",)),
        ),
        Param("form", "valid", "LMI form", choices=("valid", "thesis"), toggle=True),
        Param(
            "controller",
            "ism",
            "controller simulated",
            choices=("ism", "ism-continuous", "linear"),
            toggle=True,
        ),
        Param("G", "transpose", "sliding matrix G = B̄ᵀ or B̄†", choices=("transpose", "pinv")),
        Param("split", "corrected", "how u_max is split between u_I and u_0", choices=SPLITS),
        Param("u_Imax", PENDULUM["u_Imax"], "u_Imax for split=fixed", low=0.0),
        Param("nu", 0.2, "ν of Algorithm 3.1", low=0.0, high=1.0),
        Param("two_stage", False, "second stage: same safe set, smallest gains"),
        Param("through_z0", True, "require z(0) ∈ ℰ(R) (Theorem 1 assumes it)"),
        Param("z0", (-15 * math.pi / 180, 12 * math.pi / 45, 0.0), "initial z = (x1, x2, x_r)"),
        Param(
            "x_bar", (10 * math.pi / 45, 10 * math.pi / 35, 2.5), "constraints |x1|, |x2|, |x_r| ≤ x̄", low=0.0
        ),
        Param("D", (0.0, 1.0), "where w enters (ẋ1, ẋ2): (0, 1) is matched"),
        Param(
            "w_weight",
            0.1,
            "ε: share of an unmatched disturbance in the attractive level r² + ε² (valid form)",
            low=0.0,
        ),
        Param("t_final", 10.0, "simulated time [s]", low=0.0),
        Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.1),
    )
    design_free = ("controller", "w_amp", "w_bias", "w_omega", "tau", "t_final", "dt")
    explore_map = {
        "x": "u_max",
        "x_values": tuple(float(v) for v in np.linspace(2.0, 10.0, 7)),
        "y": "w_bar",
        "y_values": tuple(float(v) for v in np.linspace(0.0, 8.0, 7)),
    }

    start = "z0"

    def validate(self, values: Mapping[str, Any]) -> None:
        """The reference and z(0) must respect the constraints."""
        x_bar = values["x_bar"]
        if abs(values["r"]) >= x_bar[0]:
            raise InvalidInput("r", values["r"], f"must lie inside the constraint |x1| < {x_bar[0]:.4g}")
        if np.any(np.abs(values["z0"]) >= np.asarray(x_bar)):
            raise InvalidInput("z0", values["z0"], "must lie inside the constraints |z_i| < x_bar_i")

    def plant(self, setting: Mapping[str, Any]) -> PendulumPlant:
        """The nonlinear pendulum (26) with the integral state, as simulated."""
        return PendulumPlant(
            delta_p=setting["delta_p"], r=setting["r"], u_max=setting["u_max"], D=setting["D"]
        )

    def polytope(self, setting: Mapping[str, Any]) -> Polytope:
        """𝒫 of (13) in z coordinates."""
        return Polytope.box(setting["x_bar"])

    def remainder(self, setting: Mapping[str, Any], uncertain: bool = True) -> float:
        """Bound of the matched linearisation error J(c + |δ_p|)(x̄1 − sin x̄1) on |x1| ≤ x̄1, input units.

        ``uncertain=False`` leaves out the δ_p part (the bound the gain ρ is built with).
        """
        p = self.compiled(("plant constants",), PendulumPlant)  # J and c: the slider-free constants
        x1 = setting["x_bar"][0]
        delta_p = abs(float(setting["delta_p"])) if uncertain else 0.0
        return p.J * (p.c + delta_p) * (x1 - math.sin(x1))

    def delta_bar(self, setting: Mapping[str, Any]) -> float:
        """The design bound δ̄ = |δ_p| of the parametric uncertainty."""
        return abs(setting["delta_p"])

    def matched_bound(self, setting: Mapping[str, Any], form: str) -> float:
        """w̄ in the input units of (10a) (see the module notes)."""
        if form == "thesis":
            return setting["w_bar"]
        M = self.problem(setting, form).matched
        return float(np.abs(M).sum()) * setting["w_bar"] + self.remainder(setting, uncertain=False)

    def problem_key(self, setting: Mapping[str, Any]) -> tuple:
        """The structural choices: G, stages, the z0 constraint, the box, where w enters and ε."""
        return (
            setting["G"],
            setting["two_stage"],
            setting["through_z0"],
            tuple(setting["x_bar"]),
            tuple(setting["D"]),
            setting["w_weight"],
        )

    def build_problem(self, setting: Mapping[str, Any], form: str) -> Theorem1Problem:
        """The compiled Theorem 1 design for the structural choices."""
        A, B, C = self.plant(setting).linearization()
        E, Fu = np.array([[0.0], [1.0], [0.0]]), np.array([[1.0, 0.0, 0.0]])
        return Theorem1Problem(
            A,
            B,
            C,
            polytope=self.polytope(setting),
            uncertainty=(E, Fu),
            G=setting["G"],
            form=form,
            through_z0=setting["through_z0"],
            two_stage=setting["two_stage"],
            name=self.name,
            D=np.array([[setting["D"][0]], [setting["D"][1]], [0.0]]),
            disturbance_weight=setting["w_weight"],
        )

    def solve_problem(self, problem: Theorem1Problem, setting, *, form, solver) -> Design:
        """Re-solve Theorem 1 (Algorithm 3.1) for the slider values."""
        return problem.solve(
            setting["u_max"],
            self.matched_bound(setting, form),
            self.delta_bar(setting),
            r=setting["r"],
            alpha=setting["alpha"],
            gamma=setting["gamma"],
            z0=setting["z0"],
            split=setting["split"],
            u_Imax=setting["u_Imax"],
            nu=setting["nu"],
            solver=solver,
            disturbance=setting["w_bar"],
            remainder=self.remainder(setting),
        )

    def _controller(self, design: Design, setting: Mapping[str, Any], name: str | None = None):
        """The law (14) (``ism``), with (25) (``ism-continuous``), or u = Kz (``linear``), K of the design."""
        name = self.check_controller(name or setting["controller"])
        d = self.problem(setting, design.form)
        p = setting
        return design_law(IsmController, d, design, r=p["r"], dt=p["dt"], mode=name, tau=p["tau"])

    def with_gain(self, design: Design, K) -> Design:
        """``design`` with the gain ``K`` (e.g. the printed K_sim): no margins or checks, no certificate.

        It stays a design of this case (its ``status`` says the gain was given), so it runs as one.
        """
        mats = dict(self.check_design(design, True).matrices, K=np.asarray(K, dtype=float))
        return replace(design, status="gain K given", matrices=mats, margins={}, checks={})

    def disturbance(self, setting: Mapping[str, Any], design: Design | None = None):
        """The applied w(t) = w_amp sin(w_omega t) + w_bias (section 3.4: 2 sin 2t + 2)."""
        return Sinusoid(setting["w_amp"], setting["w_omega"], setting["w_bias"])

    def _simulate(self, design, setting, controller):
        """Run from z(0); metrics with the regulation error e_y = r − x1."""
        traj = self._run(design, setting, controller=controller)
        out = metrics(traj, self.polytope(setting), setting["u_max"], error=setting["r"] - traj.x[:, 0])
        out["certified"] = design.certified and controller == "ism"  # the law the certificate covers
        return traj, out

    def _batch_model(self, setting, design):
        """The falsification hook (:func:`ccbook.cases.pendulum._batch.pendulum_model`)."""
        return pendulum_model(self, setting, design)

    def compute(self, setting):
        """Design and the run of the selected controller.

        An infeasible design's reason names w̄ in the input units of (10a); the panel's reader set the
        slider ``w_bar``, so the reason says how the one follows from the other.
        """
        try:
            design = self.design(setting)
        except InfeasibleDesign as exc:
            form = self.resolve_form(setting)
            wu = self.matched_bound(setting, form)
            how = "w_bar itself (thesis form)" if form == "thesis" else "J·w_bar + (mgl/2)(x̄₁ − sin x̄₁)"
            reason = (
                f"{exc.reason} (w̄ there is the matched bound {how} = {wu:.4g} "
                f"for w_bar = {setting['w_bar']:g})"
            )
            raise InfeasibleDesign(exc.case, reason, status=exc.status) from None
        traj = self._run(design, setting, controller=setting["controller"])
        return {"design": design, "setting": setting, "traj": traj}

    def figure_data(self, setting) -> dict:
        """The design and a run of each controller (the counterparts of Figures 5–13, valid form)."""
        design = self.design(setting)
        runs = {name: self._run(design, setting, controller=name) for name in self.controllers}
        return {"design": design, "setting": setting, "runs": runs, "box": self.polytope(setting)}

    def sliding_figure(self, runs):
        """The sliding variable s(t) of (15) along the ISM runs, ``runs``: controller name → Trajectory."""
        return view.sliding_figure(runs)
