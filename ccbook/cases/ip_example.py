"""Case ``ip-example`` (chapter 4): interval predictor + MPC switched control of the section-4.4 system.

The plant ẋ₁ = −x₁ + (1 + c12 x₁)x₂ + w, ẋ₂ = (c21 x₁ − 1)x₂ + u + w is described on the box |x_i| < x̄_i by
the convex polytopic method (:mod:`ccbook.core.lpv`), predicted by (31)/(35)
(:mod:`ccbook.methods.interval.predictor`), stabilised by Lemma 6 (:mod:`ccbook.methods.interval.feedback`)
inside the safe set ℛ and by the MPC of Problem 1 (:mod:`ccbook.methods.interval.mpc`) outside it. The
controller measures nothing: it runs the predictor from the initial interval
(:mod:`ccbook.methods.interval.controller`). The true plant is integrated by explicit Euler with w(t) = a
sin(ωt) + b.

c21 defaults to 0.02, the value for which the thesis's printed vertices (±0.14 at (2, 1)) are the
polytopic description; the printed model's 0.2 gives ±1.4 and an interval width that no input can
bound (chapter 4's notebook shows both).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.base import Case, Param
from ccbook.core.lpv import polytopic_model
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.methods.interval.controller import IntervalPredictorController
from ccbook.methods.interval.feedback import IntervalFeedbackDesign
from ccbook.methods.interval.mpc import IntervalMPC
from ccbook.methods.interval.predictor import IntervalPredictor
from ccbook.sim.controllers import Linear
from ccbook.sim.disturbances import Sinusoid
from ccbook.sim.engine import metrics, simulate
from ccbook.sim.plants import IpExamplePlant

__all__ = ["IpExample", "inclusion_violations"]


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
    params = (
        Param("h", 0.2, "sampling period [s] (a multiple of dt)", low=0.0, slider=(0.05, 0.5, 0.05)),
        Param("u_max", 3.5, "input bound |u| ≤ u_max", low=0.0, high=1e3, slider=(1.0, 6.0, 0.25)),
        Param("w_lo", -0.15, "lower disturbance bound w̲ the predictor assumes", slider=(-0.5, 0.0, 0.05)),
        Param("w_hi", 0.25, "upper disturbance bound w̄ the predictor assumes", slider=(0.0, 0.5, 0.05)),
        Param(
            "alpha",
            0.03,
            "decrease rate α of (38): in (0, 1) for the valid form",
            low=0.0,
            slider=(0.005, 0.1, 0.005),
        ),
        Param("r0_bound", 40.0, "μ of R̃0 ⪯ μX1 (a tuning constant)", low=0.0, slider=(5.0, 320.0, 5.0)),
        Param("gamma", 100.0, "γ of the printed (38a) (form thesis only)", low=0.0, slider=(1.0, 200.0, 1.0)),
        Param("N", 10, "MPC horizon", low=1.0, closed=True, high=41.0, slider=(1, 20, 1)),
        Param("form", "valid", "Lemma 6 form", choices=("valid", "thesis"), toggle=True),
        Param(
            "tuning",
            "fixed",
            "fixed (alpha, r0_bound) or the best of a grid",
            choices=("fixed", "grid"),
            toggle=True,
        ),
        Param("W", 1.0, "terminal weight W = W·I", low=0.0),
        Param("H", 1e3, "stage weight H = H·I", low=0.0),
        Param("M", 1e-4, "input weight M", low=0.0),
        Param("x0", (5.0, 5.0), "true initial state (not known to the controller)"),
        Param("z0", (3.2, 3.2, 6.8, 6.9), "initial interval (x̲1, x̲2, x̄1, x̄2); must contain x0"),
        Param("x_bar", (7.0, 7.0), "state box |x_i| < x̄_i (the LPV box)", low=1e-3, closed=True, high=1e3),
        Param("c12", 0.01, "coefficient of x1·x2 in ẋ1"),
        Param("c21", 0.02, "coefficient of x1·x2 in ẋ2 (the thesis prints 0.2; its A_j need 0.02)"),
        Param("w_amp", 0.2, "true disturbance w = w_amp sin(w_omega t) + w_bias"),
        Param("w_omega", 3.0, "angular frequency of w [rad/s]", low=0.0),
        Param("w_bias", 0.05, "bias of w"),
        Param("t_final", 10.0, "simulated time [s]", low=0.0),
        Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.01),
    )
    forms = ("valid", "thesis")
    controllers = ("switched", "mpc", "feedback")
    bench_settings = ({"h": 0.2}, {"h": 0.3})
    bench_targets = {"resolve_ms": 20.0, "mpc_step_ms": 10.0, "simulate_ms": 1000.0, "mpc_over_switched": 2.8}
    design_names = ("lemma 6 (valid)", "lemma 6 (thesis)")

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

    def build_problem(self, params, form: str) -> IntervalFeedbackDesign:
        """The compiled Lemma 6 problem for this form and constraint box."""
        return IntervalFeedbackDesign(2, 1, self.polytope(params), form=form)

    def solve_problem(self, problem, params, form, solver):
        """Re-solve Lemma 6 (or tune it on the grid) for the sampled predictor of these parameters."""
        sampled = self.sampled(params)
        if params["tuning"] == "grid":
            return problem.tune(sampled, gamma=params["gamma"], solver=solver)
        return problem.solve(
            sampled, params["alpha"], params["r0_bound"], gamma=params["gamma"], solver=solver
        )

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
        from ccbook.views.intervals import explore_axes

        return explore_axes(fig, self.polytope(params))

    def explore_render(self, artists, result) -> str:
        """Redraw the tube, state, safe-set projection and control; returns the status line."""
        from ccbook.views.intervals import render_explore

        render_explore(artists, result, self.polytope(result["params"]))
        d, log = result["design"], result["log"]
        share = 1.0 - float(np.mean(log["mode"]))
        viol = inclusion_violations(result["traj"])
        cert = "certified" if d.certified else "not certified: " + ", ".join(d.failures())
        return (
            f"{d.form} form, {cert}; MPC on {share:.0%} of the samples; inclusion violations {viol}; "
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
        """For each h: the grid-tuned design and the switched and MPC-always runs (Figures 16–18)."""
        out = {}
        for h in hs:
            p = dict(params, h=h, tuning="grid")
            design = self.design(p)
            out[h] = {"design": design, **{m: self.logged_run(design, p, m) for m in ("switched", "mpc")}}
        return out

    def figures(self, params=None):
        """Counterparts of the thesis's Figures 15–18 (Agg figures)."""
        from ccbook.views.intervals import chapter4_figures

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
