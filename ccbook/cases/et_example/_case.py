"""Case ``et-example`` (chapter 5, section 5.4): event-triggered and periodic sampled control.

The plant ẋ1 = −x1 + (1 + x1)x2 + w, ẋ2 = (2x1 − 1)x2 + u + w with |u| ≤ u_max, the box |x1| < 2, |x2| < 1
and x(0) = (−1.2, 0.45). The chain of designs: Lemma 7 (K, ℰ(R), ℰ(P)) → Lemma 8 (the hold h_min, with (77))
→ Lemma 9 by Algorithm 5.2 (h̄, K2, ℰ(P_c)), then the threshold ε of the forced hold and the independent
check of h̄ (:mod:`ccbook.methods.sampled._zoh`). Lemmas 7 and 9 produce the gains: when one fails,
``InfeasibleDesign`` names it. Lemma 8 is a check of the Lemma 7 design: when (72) or (77) fails, the design
is returned *not certified*, with the failed check "Lemma 8 (72)" or "Lemma 8 (77)" named.

The defaults are the *nearest feasible setting* of the valid forms (see notebook 05): the thesis's
w_max = 0.4 and h_min = 0.1 admit no design in the valid forms; here w_max = 0.3, h_min = 0.05,
the polytopic description is taken on the box 0.65·(2, 1) that ℰ(R) must fit in, γ = 0.3,
P = 1.5 R, κ2 = 0.3, γ3 = 3, ε = 0.2. The disturbance keeps the thesis's shape,
w(t) = (w_max/2) sin 3t + w_max/2 (the thesis: 0.2 sin 3t + 0.2).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._base import Case, Param
from ccbook.cases.et_example import _view as view
from ccbook.cases.et_example._batch import et_model
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.methods.sampled import _box_data as box_data
from ccbook.methods.sampled._trigger import Rule73, SwitchedSampler
from ccbook.sim._controllers import EventTriggered, Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._disturbances import Sinusoid, WorstCase
from ccbook.sim._engine import metrics
from ccbook.sim.plants import EtExamplePlant

__all__ = ["EtExample"]


class EtExample(Case):
    """Lemmas 7–9 and the switched sampled law (68) on the section 5.4 example."""

    name = "et-example"
    chapter = 5
    view = view
    title = "Event-triggered and periodic sampled control with a minimum inter-sample time (Lemmas 7-9)"
    params = (
        Param(
            "form",
            "valid",
            "LMI forms: the workbook's valid ones or the printed ones",
            choices=("valid", "thesis"),
            toggle=True,
        ),
        Param(
            "h_min", 0.05, "minimum inter-sample time [s] (thesis: 0.1)", low=0.0, slider=(0.02, 0.15, 0.005)
        ),
        Param("u_max", 2.0, "actuator limit |u| ≤ u_max", low=0.0, high=1e4, slider=(1.0, 4.0, 0.1)),
        Param(
            "w_max",
            0.3,
            "disturbance bound |w| ≤ w_max (thesis: 0.4); below 1e-4 the LMIs are ill-scaled",
            low=1e-4,
            closed=True,
            slider=(0.05, 0.45, 0.01),
        ),
        Param("rho", 1.0, "ρ of the trigger rule (73)", low=0.0, slider=(0.2, 3.0, 0.1)),
        Param("kappa1", 0.2, "decay rate κ1 of Lemma 8", low=0.0, slider=(0.02, 1.0, 0.02)),
        Param("gamma2", 3.0, "gain γ2 of Lemma 8", low=0.0, slider=(0.5, 10.0, 0.1)),
        Param("kappa2", 0.3, "decay rate κ2 of Lemma 9", low=0.0, slider=(0.05, 1.0, 0.05)),
        Param("gamma3", 3.0, "gain γ3 of Lemma 9", low=0.0, slider=(0.5, 20.0, 0.5)),
        Param(
            "shift",
            2.0,
            "thesis form: A_max in A_ψ = A0 + A_max I (its definition gives 2)",
            low=0.0,
            closed=True,
            slider=(0.0, 2.5, 0.05),
            active_when=("form", ("thesis",)),
        ),
        Param("gamma", 0.3, "γ of Lemma 7 (thesis: 0.2)", low=0.0),
        Param("delta", 0.4486, "δ of Lemma 7 (thesis: 0.4486)", low=0.0),
        Param("p_ratio", 1.5, "c in P = c R, the switching set (the printed P is 2R)", low=1.0),
        Param(
            "lpv_scale",
            0.65,
            "valid form: the LPV description on the box lpv_scale·x_bar",
            low=0.0,
            high=1.0001,
        ),
        Param("epsilon", 0.2, "ε of the descriptor method, P3 = εP2 (thesis: 0.5)", low=0.0),
        Param("h_max", 0.5, "upper end of the search of Algorithm 5.2 [s]", low=0.0),
        Param("tol", 0.01, "bracket length at which Algorithm 5.2 stops [s]", low=0.0),
        Param("x0", (-1.2, 0.45), "initial state"),
        Param(
            "input_bound",
            False,
            "valid form: impose |Kx| ≤ u_max on ℰ(R) in Lemma 7 (then Lemma 8 covers the saturated hold)",
        ),
        Param(
            "threshold_rounds",
            4,
            "valid form: re-solves of Lemma 7 with the ball of radius ε around x(0) in ℰ(R)",
            low=0.0,
            closed=True,
            high=21.0,
        ),
        Param("x_bar", (2.0, 1.0), "state box |x_i| < x̄_i (65)", low=1e-3, closed=True, high=1e3),
        Param("t_final", 10.0, "simulated time [s]", low=0.0),
        Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.01),
        Param(
            "disturbance",
            "sinusoid",
            "w(t) = (w_max/2)(sin 3t + 1), or the worst case w_max·sign(DᵀRx)",
            choices=("sinusoid", "worst-case"),
        ),
    )
    forms = ("valid", "thesis")
    controllers = ("switched", "event", "periodic")
    #: the plant data of the chain (:func:`ccbook.cases.custom.from_matrices` sets others on an instance)
    chain_plant = box_data.SECTION54

    def validate(self, values: Mapping[str, Any]) -> None:
        """x0 strictly inside the box; h_max above h_min."""
        if np.any(np.abs(values["x0"]) >= np.asarray(values["x_bar"])):
            raise InvalidInput("x0", values["x0"], "must lie strictly inside the box |x_i| < x_bar_i")
        if values["h_max"] <= values["h_min"]:
            raise InvalidInput("h_max", values["h_max"], f"must exceed h_min = {values['h_min']:g}")

    def polytope(self, setting: Mapping[str, Any]) -> Polytope:
        """The state constraints (65) as a polytope."""
        return Polytope.box(setting["x_bar"])

    def build_problem(self, setting: Mapping[str, Any], form: str):
        """Theorem 3's chain of a form and state box, compiled (:mod:`ccbook.methods.sampled._box_data`)."""
        return box_data.box_problem(self.chain_plant, form, setting["x_bar"], setting["input_bound"])

    def problem_key(self, setting: Mapping[str, Any]) -> tuple:
        """The state box and whether Lemma 7 imposes |Kx| ≤ u_max on ℰ(R)."""
        return (tuple(setting["x_bar"]), bool(setting["input_bound"]))

    def solve_problem(self, problem, setting, *, form, solver) -> Design:
        """The whole chain, re-solving the compiled problems."""
        return self._chain(problem, setting, form, solver)["design"]

    def _chain(self, problem, setting, form, solver, fresh=False) -> dict:
        valid = None if form == "valid" else self.problem(setting, "valid", fresh)
        data = box_data.box_data(self.chain_plant, setting, form, valid=valid)
        return problem.chain(data, setting, solver=solver)

    def chain(self, setting=None, form: str | None = None, solver="CLARABEL", fresh=False) -> dict:
        """Lemma 7 → Lemma 8 → Lemma 9 (Algorithm 5.2) → threshold and check; every piece, by name."""
        setting = self.parse(setting)
        form = self.resolve_form(setting, form)
        return self._chain(self.problem(setting, form, fresh), setting, form, solver, fresh)

    def plant(self, setting: Mapping[str, Any]) -> EtExamplePlant:
        """The nonlinear plant (64a) of section 5.4."""
        return EtExamplePlant()

    def _controller(self, design: Design, setting: Mapping[str, Any], name: str | None = None):
        """``switched`` (68), ``event`` (73) everywhere, or ``periodic`` (78) everywhere."""
        name = self.check_controller(name)
        K, R, u_max = design.matrices["K"], design.matrices["R"], setting["u_max"]
        trigger = Rule73(R, self.chain_plant.B, K, u_max=u_max, rho=setting["rho"])
        h_bar = design.scalars["h_bar"]
        if name == "event":
            return EventTriggered(SaturatedLinear(K, u_max), trigger, setting["h_min"])
        if name == "periodic":
            return SampleAndHold(Linear(design.matrices["K2"]), h_bar)
        K2, P = design.matrices["K2"], design.matrices["P"]
        return SwitchedSampler(K, u_max, trigger, K2=K2, P=P, h_min=setting["h_min"], h_bar=h_bar)

    def disturbance(self, setting: Mapping[str, Any], design: Design | None = None):
        """The thesis's w(t) scaled to w_max, or the worst case w_max·sign(DᵀRx) (needs the design's R)."""
        w = setting["w_max"]
        if setting["disturbance"] == "worst-case":
            if design is None:
                raise InvalidInput("design", design, "the worst-case disturbance needs the design's R")
            return WorstCase(self.chain_plant.D.T @ design.matrices["R"], w)
        return Sinusoid(0.5 * w, 3.0, 0.5 * w)

    def _simulate(self, design, setting, controller):
        """Run from x0 and report the command line's metrics (plus the safe-set level and h_min count)."""
        traj = self._run(design, setting, controller=controller)
        out = metrics(traj, self.polytope(setting), setting["u_max"])
        level = np.einsum("ij,jk,ik->i", traj.x, design.matrices["R"], traj.x)
        out["max_safe_level"] = float(level.max())
        out["periodic_h_min_updates"] = int(round(setting["t_final"] / setting["h_min"]))
        return traj, out

    def _batch_model(self, setting, design):
        """The falsification hook (:func:`ccbook.cases.et_example._batch.et_model`)."""
        return et_model(self, setting, design)

    def compute(self, setting) -> dict:
        """The chain (every piece, by name: ``chain``), its design and the switched run from x0."""
        chain = self.chain(setting)
        design = chain["design"]
        traj = self._run(design, setting)
        return {
            "design": design,
            "setting": setting,
            "box": self.polytope(setting),
            "chain": chain,
            "traj": traj,
        }

    def figure_data(self, setting) -> dict:
        """:meth:`compute`'s data and ``event``, the run of the event-triggered law (73) alone."""
        data = self.compute(setting)
        return dict(data, event=self._run(data["design"], setting, controller="event"))
