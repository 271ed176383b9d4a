"""Case ``ip-example`` (chapter 4): interval predictor + MPC switched control of the section-4.4 system.

The plant ẋ₁ = −x₁ + (1 + c12 x₁)x₂ + w, ẋ₂ = (c21 x₁ − 1)x₂ + u + w is described on the box |x_i| < x̄_i by
the convex polytopic method (:mod:`ccbook.core._lpv`), predicted by (31)/(35)
(:mod:`ccbook.methods.interval._predictor`), stabilised by the feedback (37) inside the safe set ℛ and by the
MPC of Problem 1 (:mod:`ccbook.methods.interval._mpc`) outside it. The controller measures nothing: it runs
the predictor from the initial interval (:mod:`ccbook.methods.interval._controller`). The true plant is
integrated by explicit Euler with w(t) = a sin(ωt) + b.

Forms: ``valid`` (default, certified: :mod:`ccbook.methods.interval._certified`), ``dissipation`` (Lemma 6,
workbook) and ``thesis`` (printed (38)), all judged by the same exact conditions; every design carries the
hand-over checks of the switched law from z0 (:mod:`ccbook.methods.interval._handover`).

c21 defaults to 0.02, the value for which the thesis's printed vertices (±0.14 at (2, 1)) are the
polytopic description; the printed model's 0.2 gives ±1.4 and an interval width that no input can
bound (chapter 4's notebook shows both).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._base import Case
from ccbook.cases._setting import blame_changed
from ccbook.cases.ip_example import _view as view
from ccbook.cases.ip_example._params import PARAMS
from ccbook.cases.ip_example._recheck import recheck_stages
from ccbook.core._lpv import polytopic_model
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.methods.interval._certified import CertifiedIntervalProblem
from ccbook.methods.interval._controller import IntervalPredictorController
from ccbook.methods.interval._feedback import IntervalFeedbackProblem
from ccbook.methods.interval._handover import with_handover
from ccbook.methods.interval._mpc import IntervalMPC
from ccbook.methods.interval._predictor import IntervalPredictor
from ccbook.methods.interval._safe_set import interval_faces
from ccbook.sim._controllers import Linear
from ccbook.sim._disturbances import Sinusoid
from ccbook.sim._engine import metrics, simulate
from ccbook.sim.plants import IpExamplePlant

__all__ = ["IpExample", "inclusion_violations", "HANDOVER_STEPS"]

#: most samples the MPC phase may take from z0 before the hand-over check fails
HANDOVER_STEPS = 100


def inclusion_violations(traj, tol: float = 1e-9) -> int:
    """Steps at which x(t) leaves the reported interval [x̲(t), x̄(t)] (the last sample excluded)."""
    n = traj.x.shape[1]
    lo = np.column_stack([traj.signals[f"x_lo{i + 1}"] for i in range(n)])[:-1]
    hi = np.column_stack([traj.signals[f"x_hi{i + 1}"] for i in range(n)])[:-1]
    x = traj.x[:-1]
    scale = tol * (1.0 + np.abs(x))
    return int(np.sum(np.any((x < lo - scale) | (x > hi + scale), axis=1)))


class IpExample(Case):
    """The example of section 4.4 with the switched law (36)."""

    name = "ip-example"
    chapter = 4
    view = view
    title = "Interval predictor + MPC switched control of an uncertain nonlinear system (Lemma 6, Problem 1)"
    params = PARAMS
    forms = ("valid", "dissipation", "thesis")
    controllers = ("switched", "mpc", "feedback")
    hint_toggles = ("tuning",)
    design_free = ("N", "W", "H", "M", "x0", "w_amp", "w_omega", "w_bias", "t_final")
    explore_figsize = (8.4, 4.6)
    design_names = ("certified interval feedback", "lemma 6 (dissipation)", "lemma 6 (thesis)")
    handover_steps = HANDOVER_STEPS

    def validate(self, values: Mapping[str, Any]) -> None:
        """w̲ ≤ w̄, z0 an interval containing x0, h a multiple of dt."""
        if values["w_lo"] > values["w_hi"]:
            raise InvalidInput("w_lo", values["w_lo"], f"must be ≤ w_hi = {values['w_hi']:g} (Assumption 4)")
        z0, x0 = np.asarray(values["z0"]), np.asarray(values["x0"])
        if np.any(z0[:2] > z0[2:]):
            raise InvalidInput("z0", values["z0"], "needs x_lo ≤ x_hi: (x_lo1, x_lo2, x_hi1, x_hi2)")
        if np.any(x0 < z0[:2]) or np.any(x0 > z0[2:]):
            raise InvalidInput("z0", values["z0"], f"must contain x0 = {tuple(x0)} (Assumption 4)")
        steps = values["h"] / values["dt"]
        if abs(steps - round(steps)) > 1e-9 * steps:
            raise InvalidInput("h", values["h"], f"must be a multiple of dt = {values['dt']:g}")

    def plant(self, setting) -> IpExamplePlant:
        """The true nonlinear plant."""
        return IpExamplePlant(setting["c12"], setting["c21"])

    def polytope(self, setting) -> Polytope:
        """𝒳 = {|x_i| ≤ x̄_i} (29)."""
        return Polytope.box(setting["x_bar"])

    def predictor(self, setting=None) -> IntervalPredictor:
        """(31) from the polytopic description of the plant on the box (convex polytopic method)."""
        setting = self.parse(setting)
        plant = self.plant(setting)
        model = polytopic_model(plant.A0, plant.scheduling(setting["x_bar"]))
        return IntervalPredictor(
            plant.A0, model.vertices, plant.B, D=plant.D, w_lo=[setting["w_lo"]], w_hi=[setting["w_hi"]]
        )

    def sampled(self, setting=None):
        """(35) for the setting's h, u_max and Euler step."""
        setting = self.parse(setting)
        return self.predictor(setting).sample(setting["h"], setting["u_max"], setting["dt"])

    def build_problem(self, setting, form: str):
        """The compiled problem: :class:`CertifiedIntervalProblem` (valid) or Lemma 6 (the other forms)."""
        box = self.polytope(setting)
        return (
            CertifiedIntervalProblem(2, 1, box)
            if form == "valid"
            else IntervalFeedbackProblem(2, 1, box, form=form)
        )

    def solve_problem(self, problem, setting, *, form, solver):
        """Re-solve for the sampled predictor of these parameters; the hand-over checks are added."""
        return self._handed_over(problem, setting, form=form, solver=solver)[0]

    def _handed_over(self, problem, setting, *, form, solver):
        """``(design, law)``: the solved design with its hand-over checks and the switched law that made them.

        The law keeps the MPC inputs of the hand-over phase, so a run with it replays them instead of
        solving the same MPC steps again (:class:`IntervalPredictorController`: the controller measures
        nothing, so a run from z0 needs the same inputs).
        """
        sampled = self.sampled(setting)
        if form == "valid":
            design = problem.solve(sampled, solver=solver)
        elif setting["tuning"] == "grid":
            design = problem.tune(sampled, gamma=setting["gamma"], solver=solver)
        else:
            design = problem.solve(
                sampled, setting["alpha"], setting["r0_bound"], gamma=setting["gamma"], solver=solver
            )
        law = self.controller(design, setting, "switched", sampled=sampled)
        faces = interval_faces(self.polytope(setting))
        return with_handover(design, law, faces, max_steps=self.handover_steps), law

    def _batch_model(self, setting, design):
        """The falsification hook (:func:`ccbook.cases.ip_example._batch.ip_model`)."""
        from ccbook.cases.ip_example._batch import ip_model

        return ip_model(self, setting, design)

    def mpc(self, setting) -> IntervalMPC:
        """Problem 1 for these weights and horizon (compiled once per (N, W, H, M, box))."""
        key = ("mpc", int(setting["N"]), setting["W"], setting["H"], setting["M"], tuple(setting["x_bar"]))
        return self.compiled(
            key,
            lambda: IntervalMPC(
                2,
                1,
                self.polytope(setting),
                N=int(setting["N"]),
                W=setting["W"],
                H=setting["H"],
                M=setting["M"] * np.eye(1),
            ),
        )

    def _controller(
        self, design, setting, name: str | None = None, sampled=None
    ) -> IntervalPredictorController:
        """The IP-based controller in mode ``name`` (switched, mpc or feedback); it keeps the sample log.

        ``sampled`` is :meth:`sampled` of ``setting`` when the caller has it already (it is not computed
        again).
        """
        name = self.check_controller(name)
        mpc = None if name == "feedback" else self.mpc(setting)
        sampled = self.sampled(setting) if sampled is None else sampled
        return IntervalPredictorController(sampled, setting["z0"], name, design=design, mpc=mpc)

    def disturbance(self, setting, design=None) -> Sinusoid:
        """The true w(t)."""
        return Sinusoid(setting["w_amp"], setting["w_omega"], setting["w_bias"])

    def logged_run(self, design, setting=None, name: str | None = None):
        """``(trajectory, log)``: a run from x0 and the sample log of its controller."""
        law = self.controller(design, setting, name)
        return self.run(design, setting, controller=law), law.log

    def _simulate(self, design, setting, controller):
        """Run and report the command line's metrics, with the inclusion and MPC counts."""
        traj, log = self.logged_run(design, setting, controller)
        out = metrics(traj, self.polytope(setting), setting["u_max"])
        out.update(run_metrics(traj, log))
        return traj, out

    def compute(self, setting) -> dict:
        """Design, the switched run, its sample log and its inclusion violations.

        The run uses the law of the design's hand-over check (its MPC inputs are those of the run).
        """
        form = self.resolve_form(setting, None)
        try:
            problem = self.problem(setting, form)
            design, law = self._handed_over(problem, setting, form=form, solver="CLARABEL")
        except InvalidInput as exc:
            raise blame_changed(exc, self, setting) from None
        return self._drawing(design, setting, law)

    def _drawing(self, design, setting, law) -> dict:
        """What the panel draws: ``design`` and the run of ``law`` (its switched law) from x0."""
        traj = self.run(design, setting, controller=law)
        return {
            "design": design,
            "setting": setting,
            "box": self.polytope(setting),
            "traj": traj,
            "log": law.log,
            "inclusion_violations": inclusion_violations(traj),
        }

    def explore_stages(self, setting=None, previous=None):
        """The panel's stages: the previous design's run at ``setting``, its re-check there, then the solve.

        Parameters
        ----------
        setting : mapping, optional
        previous : dict, optional
            The panel's last drawing of a solved setting (what :meth:`explore_compute` returned).

        Returns
        -------
        first : iterator of dict, or None
            None without a previous certified-form design or when ``setting`` is not of the certified
            form; else :func:`ccbook.cases.ip_example._recheck.recheck_stages` of the previous design at
            ``setting`` (computed as it is iterated): its run, ``"certifying"``, then its re-check, whose
            ``state`` is ``"certified"`` only when every hypothesis holds there.
        rest : callable
            ``rest()`` is :meth:`explore_compute` of ``setting``: the design of this setting.
        """
        setting = self.parse(setting)

        def rest():
            return self.explore_compute(setting)

        if previous is None or self.resolve_form(setting, None) != "valid":
            return None, rest
        old = self.check_design(previous["design"], True)
        if old.form != "valid":
            return None, rest
        return recheck_stages(self, old, previous["setting"], setting), rest

    def open_loop(self, setting, c21: float):
        """The plant with u = 0 and coefficient c21, from x0 (Figure 15)."""
        setting = self.parse(setting)
        plant = IpExamplePlant(setting["c12"], c21)
        law = Linear(np.zeros((1, 2)))
        return simulate(
            plant,
            law,
            setting["x0"],
            t_final=setting["t_final"],
            dt=setting["dt"],
            disturbance=self.disturbance(setting),
        )

    def thesis_runs(self, setting=None, hs=(0.1, 0.2, 0.3, 0.5)) -> dict:
        """For each h: the design (the setting's form), the switched and MPC-always runs (Figs. 16–18)."""
        out = {}
        for h in hs:
            p = self.parse(dict(self.parse(setting), h=h, tuning="grid"))
            design = self.design(p)
            out[h] = {"design": design, **{m: self.logged_run(design, p, m) for m in ("switched", "mpc")}}
        return out

    def figure_data(self, setting) -> dict:
        """The thesis's runs (:meth:`thesis_runs`) and the open loop for c21 = 0.2 and the case's c21."""
        open_loop = {f"c21 = {c:g}": self.open_loop(setting, c) for c in (0.2, setting["c21"])}
        return {"setting": setting, "runs": self.thesis_runs(setting), "open_loop": open_loop}

    def _figures(self, data) -> dict:
        """Counterparts of the thesis's Figures 15–18 (Agg figures)."""
        setting = data["setting"]
        box, u_max = self.polytope(setting), setting["u_max"]
        return view.chapter4_figures(data["runs"], data["open_loop"], box, u_max=u_max)


def run_metrics(traj, log) -> dict:
    """The chapter-4 additions to the metrics of a run and its sample log: inclusion, MPC use, safe set."""
    mode = np.asarray(log["mode"])
    mpc_ms = [v for v, m in zip(log["mpc_ms"], mode) if m == 0]
    switches = [float(t) for t, a, b in zip(log["t"][1:], mode[:-1], mode[1:]) if a != b]
    after = [lv for lv, m in zip(log["level"], mode) if m == 1]
    return {
        "inclusion_violations": inclusion_violations(traj),
        "samples": len(mode),
        "mpc_steps": int(np.sum(mode == 0)),
        "mpc_step_ms_median": float(np.median(mpc_ms)) if mpc_ms else None,
        "mpc_statuses": {s: log["mpc_status"].count(s) for s in set(log["mpc_status"]) if s},
        "switching_times": switches,
        "max_sample_gap": float(np.max(log["sample_gap"])),
        "max_level_in_safe_set": float(np.max(after)) if after else None,
    }
