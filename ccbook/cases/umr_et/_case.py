"""Case ``umr-et`` (chapter 8, section 8.4): unicycle tracking under communication constraints.

The chapter-5 chain (Lemma 7 → Lemma 8 → Lemma 9 by Algorithm 5.2, the threshold ε, the exact check of h̄)
is applied to the error dynamics (119) (:mod:`ccbook.methods.sampled._tracking_data`); the switched law
(68)/(120) sends τ on the channel, event-triggered by (73) outside ℰ(P) and every h̄ inside, never faster
than h_min, and the robot turns τ into wheel commands on board
(:class:`ccbook.sim._error_feedback.ErrorFeedback`).

The defaults are the *nearest certified setting* (see notebook 08): with the thesis's d_max = 0.03 and its
start (e(0) = (π/2, 0.5, 1.4), ‖(e2, e3)‖ = 1.49 m while the lemniscate leaves 0.5 m to the walls) no
certificate exists; here d_max = 0.005, the start e(0) ≈ (0.47, 0.01, −0.03) and |e1| ≤ ē1 = 1 on ℰ(R).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._base import KEPT, Case, Param
from ccbook.cases.umr_et import _view as view
from ccbook.cases.umr_et._runs import Slips, tracking_table, update_counts
from ccbook.core._lru import Lru
from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._farkas import FarkasCertificate, infeasibility_certificate
from ccbook.lmi._record import Check, Design
from ccbook.methods.sampled import _tracking_data as td
from ccbook.methods.sampled._tracking_printed import printed_lemma7_checks
from ccbook.methods.sampled._trigger import Rule73, SwitchedSampler
from ccbook.sim._controllers import EventTriggered, Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._engine import metrics
from ccbook.sim._error_feedback import ErrorFeedback
from ccbook.sim._unicycle import B, Lemniscate, tracking_errors
from ccbook.sim.plants._unicycle import Unicycle
from ccbook.thesis.ch8 import DATA, LEMMA7, LEMMA9, THRESHOLD

__all__ = ["UmrEt", "Slips", "tracking_table"]


class UmrEt(Case):
    """Lemmas 7–9 and the switched sampled law (120) on the unicycle's tracking errors."""

    name = "umr-et"
    chapter = 8
    view = view
    title = "Unicycle tracking with event-triggered and periodic sampled control (section 8.4)"
    params = (
        Param(
            "form",
            "valid",
            "LMI forms: the workbook's valid ones or the printed ones",
            choices=("valid", "thesis"),
            toggle=True,
        ),
        Param(
            "h_min",
            0.001,
            "minimum inter-update time [s] (thesis: 0.001)",
            low=0.0,
            slider=(0.001, 0.02, 0.001),
        ),
        Param(
            "omega0",
            0.15,
            "reference speed ω0 of the lemniscate [rad/s]",
            low=1e-3,
            closed=True,
            slider=(0.08, 0.2, 0.01),
        ),
        Param("v_max", 0.7, "wheel limit |v| ≤ v_max [m/s]", low=0.0, slider=(0.5, 1.2, 0.05)),
        Param("omega_max", 3.0, "wheel limit |ω| ≤ ω_max [rad/s]", low=0.0, slider=(2.0, 4.0, 0.1)),
        Param(
            "d_max",
            0.005,
            "slip bound |d_i| ≤ d_max (thesis: 0.03)",
            low=0.0,
            high=1.0,
            slider=(0.001, 0.04, 0.001),
        ),
        Param("x_max", 1.5, "workspace |x| ≤ x_max [m]", low=0.0, slider=(1.2, 2.0, 0.05)),
        Param("y_max", 1.5, "workspace |y| ≤ y_max [m]", low=0.0, slider=(1.2, 2.0, 0.05)),
        Param("pose0", (0.97, 0.0, 1.1), "initial pose (x, y, θ) (thesis: 0.5, −1.4, 0)"),
        Param(
            "e1_bar", 1.0, "bound |e1| ≤ ē1 on ℰ(R) where the LPV vertices hold [rad]", low=0.0, high=3.1415
        ),
        Param("gamma", 0.2, "γ of Lemma 7 (thesis: 0.2)", low=0.0),
        Param("delta", (1.5039, 1.2501), "δ1, δ2 of Lemma 7 (thesis: 1.5039, 1.2501)", low=0.0),
        Param("p_ratio", 3.0, "c in P = c R, the switching set (the printed P is about 1.8 R)", low=1.0),
        Param("kappa1", 0.1, "decay rate κ1 of Lemma 8", low=0.0),
        Param("gamma2", 10.0, "gain γ2 of Lemma 8 (thesis: 0.2)", low=0.0),
        Param("kappa2", 0.05, "decay rate κ2 of Lemma 9", low=0.0),
        Param("gamma3", 10.0, "gain γ3 of Lemma 9", low=0.0),
        Param("epsilon", 0.1, "ε of the descriptor method, P3 = εP2 (thesis: 0.5)", low=0.0),
        Param("hold_scale", 8.0, "s of Lemma 7's channel s·B for the saturated hold (δ ≤ s·w_max)", low=0.0),
        Param("input_bound", True, "Lemma 9 LMI |K2 e| ≤ τ_max on ℰ(P) (checked exactly either way)"),
        Param("shift", 0.5261, "thesis form: A_max in A0 + A_max I (printed 0.5261)", low=0.0, closed=True),
        Param("rho", 1.0, "ρ of the trigger rule (73)", low=0.0, slider=(0.2, 3.0, 0.1)),
        Param("h_max", 0.3, "upper end of the search of Algorithm 5.2 [s]", low=0.0),
        Param("tol", 0.005, "bracket length at which Algorithm 5.2 stops [s]", low=0.0),
        Param("t_final", 42.0, "simulated time [s] (one lap at ω0 = 0.15 takes 41.9 s)", low=0.0),
        Param("dt", 1e-3, "Euler step [s] (at most h_min)", low=0.0, high=0.01),
        Param(
            "slips",
            "thesis",
            "the thesis's slips scaled to d_max, or random ones in [−d_max, d_max]",
            choices=("thesis", "random"),
        ),
        Param("seed", 0, "seed of the random slips", low=-1),
    )
    forms = ("valid", "thesis")
    controllers = ("switched", "event", "periodic", "every-h_min", "switched-wheels")

    start = "pose0"

    #: a start in ℰ(R) − ℰ(R_s) outside ℰ(P) at the defaults (e(0) ≈ (0.72, 0.03, −0.03)): rule (73)
    #: sends first, the periodic law takes over inside ℰ(P) (notebook 08; the default start lies in ℰ(P))
    outside_start = (0.96, 0.0, 0.85)

    def thesis_start(self) -> dict:
        """Overrides of section 8.4's data: its slips (d_max = 0.03) and its start (0.5, −1.4, 0)."""
        return {"d_max": DATA["d_max"], "pose0": DATA["pose0"]}

    def printed_design(self, setting=None) -> Design:
        """Section 8.4's printed point as a Design, to run the thesis's gains: **not certified**.

        Lemma 7's R, P, K (the trigger (73), ℰ(P)), Lemma 9's K2 and h̄ = 0.2 s, Lemma 7's τ_max =
        (4.1663, 1.1472), R_s = 7.1352·I. It has no LMI margins (nothing was solved), so it is not
        feasible; its checks are the necessary condition of (70a), (70c) at the printed point
        (:func:`ccbook.methods.sampled._tracking_printed.printed_lemma7_checks`) and e(0) ∈ ℰ(R).
        """
        setting = self.parse(setting)
        R = np.array(LEMMA7["R"])
        e0 = self.initial_error(setting)
        level = float(e0 @ R @ e0)
        checks = dict(printed_lemma7_checks())
        checks["x0_in_safe_set"] = Check("x0_in_safe_set", level <= 1.0, level, "x0ᵀ R x0 ≤ 1 (printed R)")
        tau = DATA["tau_max_lemma7"]
        return Design(
            name=self.name,
            form="thesis",
            matrices={
                "R": R,
                "P": np.array(LEMMA7["P"]),
                "K": np.array(LEMMA7["K"]),
                "K2": np.array(LEMMA9["K2"]),
                "R_s": THRESHOLD["R_s"] * np.eye(3),
            },
            scalars={"h_bar": LEMMA9["h_bar"], "tau1_max": tau[0], "tau2_max": tau[1]},
            solver="printed",
            status="printed",
            checks=checks,
            params=dict(setting),
        )

    def lemma_certificate(self, setting=None, lemma: str = "lemma7") -> FarkasCertificate:
        """A Farkas certificate that Lemma 7, or Lemma 9's LMIs, have no solution at ``setting``.

        ``lemma="lemma7"``: Lemma 7 is solved first (it sets the compiled problem's Parameters).
        ``lemma="lemma9"``: the chain is run, and the certificate concerns the last period Algorithm 5.2
        tested — h_min when the chain reports that the LMIs fail already there — with the margin t ≥ 0
        (no solution even without a margin). ``proof`` is False when the LMIs have a solution or when no
        certificate passes the numpy check (:mod:`ccbook.lmi._farkas`).
        """
        if lemma not in ("lemma7", "lemma9"):
            raise InvalidInput("lemma", lemma, "must be 'lemma7' or 'lemma9'")
        setting = self.parse(setting)
        form = self.resolve_form(setting)
        problem = self.problem(setting, form)
        try:
            if lemma == "lemma7":
                problem.lemma7_at(td.tracking_data(self.derived(setting), setting, form), setting)
            else:
                self._chain(problem, setting, form, "CLARABEL")
        except InfeasibleDesign:
            pass
        if lemma == "lemma7":
            return infeasibility_certificate(problem.lemma7.program.problem)
        program = problem.lemma9.program
        return infeasibility_certificate(program.problem, [program.variables["t"] >= 0])

    def validate(self, values: Mapping[str, Any]) -> None:
        """h_max above h_min, dt at most h_min; the reference fits the workspace and the wheels (raises)."""
        if values["h_max"] <= values["h_min"]:
            raise InvalidInput("h_max", values["h_max"], f"must exceed h_min = {values['h_min']:g}")
        if values["dt"] > values["h_min"] * (1 + 1e-9):
            raise InvalidInput("dt", values["dt"], f"must not exceed h_min = {values['h_min']:g}")
        try:
            self.derived(values)
        except InvalidInput as exc:  # name the case's parameters, not the derived quantity
            keys = {"workspace": "x_max/y_max", "v_d_range": "omega0"}.get(exc.argument)
            if keys is None:
                raise
            values = tuple(values[k] for k in keys.split("/"))
            raise InvalidInput(
                keys, values[0] if len(values) == 1 else values, exc.problem, hint=exc.hint
            ) from None

    def polytope(self, setting: Mapping[str, Any]) -> Polytope:
        """The workspace as a polytope in the pose (x, y, θ) (θ free)."""
        a, b = 1.0 / setting["x_max"], 1.0 / setting["y_max"]
        return Polytope(np.array([[a, 0, 0], [-a, 0, 0], [0, b, 0], [0, -b, 0]]))

    def problem_key(self, setting: Mapping[str, Any]) -> tuple:
        """D (ω_max, v_max), the workspace faces (radius r) and the input-bound LMI are compiled in."""
        s = self.derived(setting)
        ib = bool(setting["input_bound"])
        return (ib, setting["hold_scale"], setting["omega_max"], setting["v_max"], round(s.radius, 12))

    def derived(self, setting: Mapping[str, Any]) -> td.TrackingSetting:
        """Reference bounds → LPV vertices, D, τ limits, faces: computed once per setting, passed down."""
        return self.__dict__.setdefault("_derived", td.SettingCache())(setting)

    def build_problem(self, setting: Mapping[str, Any], form: str):
        """Theorem 3's chain, compiled (:func:`ccbook.methods.sampled._tracking_data.tracking_problem`)."""
        return td.tracking_problem(self.derived(setting), setting, form)

    def solve_problem(self, problem, setting, *, form, solver) -> Design:
        """The whole chain, re-solving the compiled problems."""
        return self._chain(problem, setting, form, solver)["design"]

    def _chain(self, problem, setting, form, solver, start=None) -> dict:
        data = td.tracking_data(self.derived(setting), setting, form)
        return problem.chain(data, setting, solver=solver, start=start)

    def chain(self, setting=None, form=None, solver="CLARABEL", fresh=False, start=None) -> dict:
        """The whole chain (:meth:`ccbook.methods.sampled._theorem3.Theorem3Problem.chain`): every piece.

        ``start``: a previous h̄ for Lemma 9's grid search (``None``, the default: cold, as the CLI).
        """
        setting = self.parse(setting)
        form = self.resolve_form(setting, form)
        return self._chain(self.problem(setting, form, fresh), setting, form, solver, start)

    def lemma8_bound(self, setting=None, h_hi: float = 0.5, tol: float = 0.002) -> tuple[float, int]:
        """The largest hold for which Lemma 8's (72) holds with the design's K, R: ``(h, solves)``."""
        setting = self.parse(setting)
        form = self.resolve_form(setting)
        result = self.chain(setting, form)
        problem = self.problem(setting, form)
        return problem.largest_hold(result["data"], result["design"], setting, h_hi=h_hi, tol=tol)

    def error_polytope(self, setting: Mapping[str, Any], form: str = "valid") -> Polytope:
        """The constraints of the certificate on e (workspace polygon, or the faces of (102) as printed)."""
        return self.derived(setting).faces(form)

    def initial_error(self, setting: Mapping[str, Any]) -> np.ndarray:
        """e(0) of (97) from ``pose0`` and the reference at t = 0, shape (3,)."""
        return self.derived(setting).e0

    def _batch_model(self, setting, design):
        """The falsification hook (:func:`ccbook.cases.umr_et._batch.umr_et_model`)."""
        from ccbook.cases.umr_et._batch import umr_et_model

        return umr_et_model(self, setting, design)

    def plant(self, setting: Mapping[str, Any]) -> Unicycle:
        """The kinematics (96), wheels saturated at (v_max, ω_max)."""
        return Unicycle(u_max=(setting["v_max"], setting["omega_max"]))

    def law_data(self, design: Design, setting: Mapping[str, Any]) -> dict:
        """The numbers both paths build the law from: gains, τ limits, ρ, h_min, h̄."""
        m = design.matrices
        return {
            "gains": {"K": m["K"], "K2": m["K2"], "P": m["P"], "R": m["R"], "B": B},
            "rho": setting["rho"],
            "tau_max": (design.scalars["tau1_max"], design.scalars["tau2_max"]),
            "h_min": setting["h_min"],
            "h_bar": design.scalars["h_bar"],
        }

    def _controller(self, design: Design, setting: Mapping[str, Any], name: str | None = None):
        """The law by name: ``switched`` (120), ``event``, ``periodic``, ``every-h_min``, ``switched-wheels``.

        ``switched-wheels`` is (120) with the wheel command held instead of τ (not certified). Each is
        the sampled law of chapter 5 on the errors inside :class:`ccbook.sim._error_feedback.ErrorFeedback`
        (kernels: :meth:`run` steps them compiled through :func:`ccbook.loops.simulate`).
        """
        name = self.check_controller(name)
        law = self.law_data(design, setting)
        g, lim, h_bar, h_min = law["gains"], law["tau_max"], law["h_bar"], law["h_min"]
        trigger = Rule73(g["R"], B, g["K"], u_max=lim, rho=law["rho"])
        if name == "event":
            inner = EventTriggered(SaturatedLinear(g["K"], lim), trigger, h_min)
        elif name == "periodic":
            inner = SampleAndHold(Linear(g["K2"]), h_bar)
        elif name == "every-h_min":
            inner = SampleAndHold(SaturatedLinear(g["K"], lim), h_min)
        else:
            inner = SwitchedSampler(g["K"], lim, trigger, K2=g["K2"], P=g["P"], h_min=h_min, h_bar=h_bar)
        return ErrorFeedback(inner, Lemniscate(setting["omega0"]), hold_wheels=name == "switched-wheels")

    def disturbance(self, setting: Mapping[str, Any], design: Design | None = None):
        """The slips (d1, d2)."""
        if setting["slips"] == "random":
            from ccbook.sim._disturbances import RandomPiecewise

            rng = np.random.default_rng(int(setting["seed"]))
            d = setting["d_max"]
            return RandomPiecewise((d, d), 0.5, rng, t_final=setting["t_final"], lower=(-d, -d))
        return Slips(setting["d_max"])

    def _simulate(self, design, setting, controller):
        """Run from pose0; metrics with ``rms`` (e_theta [deg], e_xy [m], means as in Table 4) and updates."""
        traj = self._run(design, setting, controller=controller)
        ref = Lemniscate(setting["omega0"])
        err = tracking_errors(traj.x, ref.pose(traj.t))
        out = metrics(traj, self.polytope(setting), (setting["v_max"], setting["omega_max"]), error=err)
        table = tracking_table(traj, ref)
        out["rms"] = {"e_theta": table["e_theta_deg"]["mean"], "e_xy": table["e_xy_m"]["mean"]}
        out["table4"] = table
        periodic = int(round(setting["t_final"] / setting["h_min"]))
        out["periodic_h_min_updates"] = periodic
        out["bandwidth_saved"] = 1.0 - out["updates"] / periodic
        out["certified"] = design.certified
        if controller == "switched":
            out["update_counts"] = update_counts(traj)
        return traj, out

    def compute(self, setting) -> dict:
        """The chain (every piece by name: ``chain``), its design and the switched run from pose0.

        Lemma 9's search starts at the last h̄ shown. The panel's h̄ comes from the same grid rule as
        ``python -m ccbook design umr-et`` (:mod:`ccbook.methods.sampled._algorithm52`) but searched from
        the h̄ this instance last computed for the same compiled problems (``design.scalars["lemma9_start"]``),
        in about two solves: the same h̄ whenever the periods that pass form an interval, and certified
        by its own solve and the exact ``sampled_check`` in every case.
        """
        form = self.resolve_form(setting)
        key = ("explore h_bar", form, *self.problem_key(setting))
        last = self.__dict__.setdefault("_explore_h_bar", Lru(KEPT))  # one per compiled problem kept
        chain = self.chain(setting, form, start=last.peek(key))
        design = chain["design"]
        last.put(key, design.scalars["h_bar"])
        return {"design": design, "setting": setting, "chain": chain, "traj": self._run(design, setting)}

    def _explore_figure(self, fig, setting):
        """Path in the workspace, the e2–e3 sets, the errors and the update instants."""
        return view.explore_figure(fig, setting)
