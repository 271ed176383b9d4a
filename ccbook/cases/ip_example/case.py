"""Case ``ip-example`` (chapter 4): interval predictor + MPC switched control of the section-4.4 system.

The plant ẋ₁ = −x₁ + (1 + c12 x₁)x₂ + w, ẋ₂ = (c21 x₁ − 1)x₂ + u + w is described on the box |x_i| < x̄_i by
the convex polytopic method (:mod:`ccbook.core.lpv`), predicted by (31)/(35)
(:mod:`ccbook.methods.interval.predictor`), stabilised by the feedback (37) inside the safe set ℛ and by the
MPC of Problem 1 (:mod:`ccbook.methods.interval.mpc`) outside it. The controller measures nothing: it runs
the predictor from the initial interval (:mod:`ccbook.methods.interval.controller`). The true plant is
integrated by explicit Euler with w(t) = a sin(ωt) + b.

Forms: ``valid`` (default, certified: :mod:`ccbook.methods.interval.certified`), ``dissipation`` (Lemma 6,
workbook) and ``thesis`` (printed (38)), all judged by the same exact conditions; every design carries the
hand-over checks of the switched law from z0 (:mod:`ccbook.methods.interval.handover`).

c21 defaults to 0.02, the value for which the thesis's printed vertices (±0.14 at (2, 1)) are the
polytopic description; the printed model's 0.2 gives ±1.4 and an interval width that no input can
bound (chapter 4's notebook shows both).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.base import Case
from ccbook.cases.ip_example.params import PARAMS
from ccbook.cases.ip_example.view import chapter4_figures, explore_axes, render_explore
from ccbook.core.lpv import polytopic_model
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.methods.interval.certified import CertifiedIntervalDesign
from ccbook.methods.interval.controller import IntervalPredictorController
from ccbook.methods.interval.feedback import IntervalFeedbackDesign
from ccbook.methods.interval.handover import with_handover
from ccbook.methods.interval.mpc import IntervalMPC
from ccbook.methods.interval.predictor import IntervalPredictor
from ccbook.methods.interval.safe_set import interval_faces
from ccbook.sim.controllers import Linear
from ccbook.sim.disturbances import Sinusoid
from ccbook.sim.engine import metrics, simulate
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
    title = "Interval predictor + MPC switched control of an uncertain nonlinear system (Lemma 6, Problem 1)"
    params = PARAMS
    forms = ("valid", "dissipation", "thesis")
    controllers = ("switched", "mpc", "feedback")
    bench_settings = ({"h": 0.2}, {"h": 0.3})
    hint_toggles = ("tuning",)
    design_free = ("N", "W", "H", "M", "x0", "w_amp", "w_omega", "w_bias", "t_final")
    explore_figsize = (8.4, 4.6)
    bench_targets = {"resolve_ms": 10.0, "mpc_step_ms": 10.0, "simulate_ms": 1000.0, "mpc_over_switched": 2.8}
    bench_targets |= {"cycle_ms": 150.0, "resolve_over_solver": 1.5}
    design_names = ("certified interval feedback", "lemma 6 (dissipation)", "lemma 6 (thesis)")

    def validate(self, params: Mapping[str, Any]) -> None:
        """w̲ ≤ w̄, z0 an interval containing x0, h a multiple of dt."""
        if params["w_lo"] > params["w_hi"]:
            raise InvalidInput("w_lo", params["w_lo"], f"must be ≤ w_hi = {params['w_hi']:g} (Assumption 4)")
        z0, x0 = np.asarray(params["z0"]), np.asarray(params["x0"])
        if np.any(z0[:2] > z0[2:]):
            raise InvalidInput("z0", params["z0"], "needs x_lo ≤ x_hi: (x_lo1, x_lo2, x_hi1, x_hi2)")
        if np.any(x0 < z0[:2]) or np.any(x0 > z0[2:]):
            raise InvalidInput("z0", params["z0"], f"must contain x0 = {tuple(x0)} (Assumption 4)")
        steps = params["h"] / params["dt"]
        if abs(steps - round(steps)) > 1e-9 * steps:
            raise InvalidInput("h", params["h"], f"must be a multiple of dt = {params['dt']:g}")

    def plant(self, params) -> IpExamplePlant:
        """The true nonlinear plant."""
        return IpExamplePlant(params["c12"], params["c21"])

    def polytope(self, params) -> Polytope:
        """𝒳 = {|x_i| ≤ x̄_i} (29)."""
        return Polytope.box(params["x_bar"])

    def predictor(self, params) -> IntervalPredictor:
        """(31) from the polytopic description of the plant on the box (convex polytopic method)."""
        plant = self.plant(params)
        model = polytopic_model(plant.A0, plant.scheduling(params["x_bar"]))
        return IntervalPredictor(
            plant.A0, model.vertices, plant.B, D=plant.D, w_lo=[params["w_lo"]], w_hi=[params["w_hi"]]
        )

    def sampled(self, params):
        """(35) for the parameters' h, u_max and Euler step."""
        return self.predictor(params).sample(params["h"], params["u_max"], params["dt"])

    def build_problem(self, params, form: str):
        """The compiled problem: :class:`CertifiedIntervalDesign` (valid) or Lemma 6 (the other forms)."""
        box = self.polytope(params)
        return (
            CertifiedIntervalDesign(2, 1, box)
            if form == "valid"
            else IntervalFeedbackDesign(2, 1, box, form=form)
        )

    def solve_problem(self, problem, params, *, form, solver):
        """Re-solve for the sampled predictor of these parameters; the hand-over checks are added."""
        sampled = self.sampled(params)
        if form == "valid":
            design = problem.solve(sampled, solver=solver)
        elif params["tuning"] == "grid":
            design = problem.tune(sampled, gamma=params["gamma"], solver=solver)
        else:
            design = problem.solve(
                sampled, params["alpha"], params["r0_bound"], gamma=params["gamma"], solver=solver
            )
        law = self.controller(design, params, "switched")
        return with_handover(design, law, interval_faces(self.polytope(params)), max_steps=HANDOVER_STEPS)

    def falsify_model(self, params: Mapping[str, Any], design):
        """The falsification hook (:func:`ccbook.cases.ip_example.batch.ip_model`)."""
        from ccbook.cases.ip_example.batch import ip_model

        return ip_model(self, params, design)

    def mpc(self, params) -> IntervalMPC:
        """Problem 1 for these weights and horizon (compiled once per (N, W, H, M, box))."""
        key = ("mpc", int(params["N"]), params["W"], params["H"], params["M"], tuple(params["x_bar"]))
        return self.compiled(
            key,
            lambda: IntervalMPC(
                2, 1, self.polytope(params), N=int(params["N"]), W=params["W"], H=params["H"],
                M=params["M"] * np.eye(1),
            ),
        )  # fmt: skip

    def controller(self, design, params, name: str | None = None) -> IntervalPredictorController:
        """The IP-based controller in mode ``name`` (switched, mpc or feedback); it keeps the sample log."""
        name = self.check_controller(name)
        mpc = None if name == "feedback" else self.mpc(params)
        return IntervalPredictorController(self.sampled(params), params["z0"], name, design=design, mpc=mpc)

    def disturbance(self, params, design=None) -> Sinusoid:
        """The true w(t)."""
        return Sinusoid(params["w_amp"], params["w_omega"], params["w_bias"])

    def logged_run(self, design, params, name: str | None = None):
        """``(trajectory, log)``: a run from x0 and the sample log of its controller."""
        law = self.controller(design, params, name)
        return self.run(design, params, controller=law), law.log

    def simulate(self, params, controller=None, design=None):
        """Run and report the command line's metrics, with the inclusion and MPC counts."""
        traj, log = self.logged_run(design or self.design(params), params, controller)
        out = metrics(traj, self.polytope(params), params["u_max"])
        out.update(run_metrics(traj, log))
        return traj, out

    def explore_compute(self, params):
        """Design, the switched run and its sample log."""
        design = self.design(params)
        traj, log = self.logged_run(design, params, "switched")
        return {"design": design, "traj": traj, "log": log, "params": dict(params)}

    def explore_figure(self, fig, params):
        """Four panels: x1 and x2 with the interval tube, the phase plane with ℛ, the control."""
        return explore_axes(fig, self.polytope(params))

    def explore_render(self, artists, result) -> str:
        """Redraw the tube, state, safe-set projection and control; returns the status line."""
        render_explore(artists, result, self.polytope(result["params"]))
        d, log = result["design"], result["log"]
        share = 1.0 - float(np.mean(log["mode"]))
        viol = inclusion_violations(result["traj"])
        return (
            f"{d.form} form; MPC on {share:.0%} of the samples; inclusion violations {viol}; "
            f"max |u| = {np.max(np.abs(result['traj'].u)):.2f}"
        )

    def open_loop(self, params, c21: float):
        """The plant with u = 0 and coefficient c21, from x0 (Figure 15)."""
        plant = IpExamplePlant(params["c12"], c21)
        law = Linear(np.zeros((1, 2)))
        return simulate(
            plant,
            law,
            params["x0"],
            t_final=params["t_final"],
            dt=params["dt"],
            disturbance=self.disturbance(params),
        )

    def thesis_runs(self, params, hs=(0.1, 0.2, 0.3, 0.5)) -> dict:
        """For each h: the design (parameters' form), the switched and MPC-always runs (Figs. 16–18)."""
        out = {}
        for h in hs:
            p = dict(params, h=h, tuning="grid")
            design = self.design(p)
            out[h] = {"design": design, **{m: self.logged_run(design, p, m) for m in ("switched", "mpc")}}
        return out

    def figures(self, params=None):
        """Counterparts of the thesis's Figures 15–18 (Agg figures)."""
        params = self.parse(params)
        open_loop = {f"c21 = {c:g}": self.open_loop(params, c) for c in (0.2, params["c21"])}
        return chapter4_figures(
            self.thesis_runs(params), open_loop, self.polytope(params), u_max=params["u_max"]
        )

    def bench_extra(self, settings, runs):
        """One MPC step, and the 10 s switched loop against MPC-always, measured in the same run."""
        import time

        params = dict(settings[0])
        design = self.design(params)
        repeats = max(3, runs // 4)
        times = {"switched": [], "mpc": []}
        steps, share = [], []
        for _ in range(repeats):
            for name in ("switched", "mpc"):
                start = time.perf_counter()
                _, log = self.logged_run(design, params, name)
                times[name].append(1e3 * (time.perf_counter() - start))
                if name == "mpc":
                    steps.extend(log["mpc_ms"])
                else:
                    share.append(1.0 - float(np.mean(log["mode"])))
        switched, always = np.median(times["switched"]), np.median(times["mpc"])
        return {
            "switched_10s_ms": float(switched),
            "mpc_always_10s_ms": float(always),
            "mpc_over_switched": float(always / switched),
            "mpc_step_ms": float(np.median(steps)),
            "mpc_share_switched": float(np.median(share)),
        }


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
