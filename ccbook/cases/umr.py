"""Cases ``umr-lemniscate`` and ``umr-sine`` (section 7.5): unicycle tracking with the unit-vector ISM.

One class, :class:`UmrCase`, holds everything; the two cases differ only in the reference, the
workspace, the initial pose and the printed numbers. The defaults are the workbook's **certified
setting**; :meth:`UmrCase.thesis_setting` gives the overrides of the thesis's setting (printed
d_max = 0.8, κ = 0.5, printed gains and shares, the printed start), which is not certified.

Why the thesis's setting cannot be certified (worked out in notebook 07): the ISM gain (110) must
fit the smallest channel budget on the whole safe set, ζ = κ + F_max + A_max‖e‖ ≤ u_I,i max, with
A_max = (1 + d_max)ω_max from the turn-rate coupling and u_I,2 max < v_max − v̄_d. That bounds ‖e‖ on
ℰ(R) to a few centimetres and degrees, so only starts near the reference are covered.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases.base import Case, Param
from ccbook.cases.umr_batch import umr_model
from ccbook.lmi.record import Design
from ccbook.methods.ism.theorem4 import Theorem4Design, reference_data
from ccbook.methods.ism.unit_vector import MODES, TrackingIsm, UnitVectorGain
from ccbook.sim.disturbances import Sinusoid
from ccbook.sim.engine import metrics
from ccbook.sim.unicycle import Lemniscate, Sine, Unicycle, tracking_errors
from ccbook.thesis.ch7 import BOUNDS, LEMNISCATE, SINE
from ccbook.views.umr import UmrViews

__all__ = [
    "UmrCase",
    "UmrLemniscate",
    "UmrSine",
    "ExtremeSlip",
    "run_table",
]


class ExtremeSlip:
    """Square-wave slips d_i = ±d_max (the extremes of the admissible set), at 0.7 and 0.45 Hz."""

    q = 2

    def __init__(self, d_max: float):
        self.d_max = float(d_max)

    def __call__(self, t: float, x: tuple) -> tuple:
        """The slips (d1, d2) at time t."""
        m = self.d_max
        return (m if math.sin(4.4 * t) >= 0 else -m, m if math.sin(2.8 * t + 1.0) >= 0 else -m)

    def samples(self, t) -> np.ndarray:
        """The slips at the times t (N,), shape (N, 2)."""
        t = np.asarray(t, dtype=float)
        m = self.d_max
        return np.column_stack(
            [np.where(np.sin(4.4 * t) >= 0, m, -m), np.where(np.sin(2.8 * t + 1.0) >= 0, m, -m)]
        )


def run_table(traj) -> dict:
    """Tables 2-3 computed from a run: (max, min, mean) of e_θ [deg] and e_xy = ‖(e_x, e_y)‖ [m].

    At each instant one sample: e_θ,RMS(t) = |e1(t)| and e_xy,RMS(t) = √(e_x² + e_y²); the tables'
    max equals the initial errors (91.7° ≈ e1(0) = 90°, 0.4 m = |e_x(0)|), which is this reading.
    """
    e_th = np.degrees(np.abs(traj.signals["e1"]))
    e_xy = np.hypot(traj.signals["e2"], traj.signals["e3"])
    return {
        name: (float(v.max()), float(v.min()), float(v.mean()))
        for name, v in (("e_theta", e_th), ("e_xy", e_xy))
    }


def _params(printed: dict, walls: tuple, pose0: tuple) -> tuple[Param, ...]:
    return (
        Param(
            "v_max", BOUNDS["v_max"], "linear speed limit |v| ≤ v_max [m/s]", low=0.0, slider=(0.4, 1.2, 0.05)
        ),
        Param(
            "omega_max",
            BOUNDS["omega_max"],
            "turn-rate limit |ω| ≤ ω_max [rad/s]",
            low=0.0,
            slider=(1.0, 4.0, 0.1),
        ),
        Param(
            "d_max",
            0.03,
            "design slip bound |d_i| ≤ d_max (printed 0.8)",
            low=0.0,
            high=1.0,
            closed=True,
            slider=(0.0, 0.3, 0.01),
        ),
        Param("omega0", printed["omega0"], "reference speed ω0 [rad/s]", low=0.0, slider=(0.05, 0.3, 0.01)),
        Param(
            "x_wall",
            walls[0],
            "workspace |x| ≤ x_wall [m]",
            low=0.0,
            slider=(1.1, 3.0, 0.1) if walls[0] < 10 else None,
        ),
        Param("y_wall", walls[1], "workspace |y| ≤ y_wall [m]", low=0.0, slider=(1.05, 2.0, 0.05)),
        Param("pose0", pose0, "initial pose (x, y, θ) [m, m, rad] (certified start near the reference)"),
        Param("kappa", 0.05, "reaching margin κ of (110)", low=0.0, slider=(0.01, 0.5, 0.01)),
        Param("gamma", printed["gamma"], "γ of (114a) (decay rate)", low=0.0),
        Param("eps", 0.01, "ε of the continuous ISM (116)", low=0.0),
        Param("u0_share", (0.3, 0.3), "share of τ̄_i given to u0 (the rest to u_I)", low=0.0, high=1.0),
        Param(
            "e1_cap", math.pi / 2, "largest |e1| bound ē1 used for the vertices (< π)", low=0.0, high=math.pi
        ),
        Param("through_e0", False, "impose e(0) ∈ ℰ(R) in the LMIs (otherwise only checked)"),
        Param(
            "slip",
            "thesis",
            "applied slips: printed d1, d2 or ±d_max square waves",
            choices=("thesis", "extreme"),
        ),
        Param("gains", "design", "simulate the solved K or the printed K", choices=("design", "printed")),
        Param("form", "valid", "LMI form", choices=("valid", "thesis"), toggle=True),
        Param("controller", MODES[0], "controller simulated", choices=MODES),
        Param("t_final", 45.0, "simulated time [s]", low=0.0, high=600.0),
        Param("dt", 1e-3, "Euler step [s] (the QBot2's 1 kHz)", low=0.0, high=0.02),
    )


class UmrCase(UmrViews, Case):
    """The unicycle tracking of section 7.5 for one reference (set by the subclasses)."""

    chapter = 7
    #: the name Theorem 4's designs carry, for both references
    design_names = ("umr",)
    forms = ("valid", "thesis")
    controllers = MODES
    printed: dict = {}
    reference_class = Lemniscate
    bench_settings = ({}, {"kappa": 0.06})
    bench_targets = {"cycle_ms": 200.0}

    start = "pose0"

    def reference(self, params: Mapping[str, Any]):
        """The reference curve (98) at the chosen speed ω0 (one object per ω0: it keeps its bounds)."""
        omega0 = params["omega0"]
        return self.compiled(("reference", omega0), lambda: self.reference_class(omega0))

    def walls(self, params: Mapping[str, Any]) -> tuple:
        """(x_bounds, y_bounds) of the workspace."""
        return (-params["x_wall"], params["x_wall"]), (-params["y_wall"], params["y_wall"])

    def reference_data(self, params: Mapping[str, Any]) -> dict:
        """The reference's bounds within the walls and the wheel limits (InvalidInput if it breaks them)."""
        xb, yb = self.walls(params)
        ref = self.reference(params)
        return reference_data(
            ref, xb, yb, v_max=params["v_max"], omega_max=params["omega_max"], t_final=params["t_final"]
        )

    def validate(self, params: Mapping[str, Any]) -> None:
        """The reference must respect the wheel limits and stay inside the workspace."""
        self.reference_data(params)

    def thesis_setting(self) -> dict:
        """Overrides that give the thesis's setting (printed numbers, printed start): not certified."""
        pr = self.printed
        over = {"d_max": BOUNDS["d_max"], "kappa": pr["kappa"], "pose0": pr["pose0"], "form": "thesis"}
        over.update(gains="printed", y_wall=pr["y_bounds"][1])
        if math.isfinite(pr["x_bounds"][1]):
            over["x_wall"] = pr["x_bounds"][1]
        return over

    def initial_error(self, params: Mapping[str, Any]) -> np.ndarray:
        """e(0) of (97) for the initial pose and the reference at t = 0."""
        return tracking_errors(np.asarray(params["pose0"]), np.asarray(self.reference(params)(0.0)[:3]))

    def _inputs(self, params, form):
        xb, yb = self.walls(params)
        pr = self.printed
        return dict(
            params,
            x_bounds=xb,
            y_bounds=yb,
            u0max_printed=pr["u0max"],
            u_Imax_printed=pr["u_Imax"],
            a_max_printed=BOUNDS["A2_max"],
            xy=pr["xy"],
            form=form,
        )

    def problem_key(self, params: Mapping[str, Any]) -> tuple:
        """The reference speed shapes the problem (the LMIs are cached inside per bound set)."""
        return (params["omega0"],)

    def build_problem(self, params: Mapping[str, Any], form: str) -> Theorem4Design:
        """The Theorem 4 design object for this reference."""
        return Theorem4Design(self.reference(params), form)

    def solve_problem(self, problem, params, *, form, solver) -> Design:
        """Theorem 4 at these parameters (see :mod:`ccbook.methods.ism.theorem4`)."""
        return problem.solve(self._inputs(params, form), self.initial_error(params), solver)

    def plant(self, params: Mapping[str, Any]) -> Unicycle:
        """The kinematics (96) with the wheel limits inside the plant."""
        return Unicycle(u_max=(params["v_max"], params["omega_max"]))

    def controller(self, design: Design, params, name: str | None = None):
        """The tracking law (106) with the design's (or the printed) K."""
        name = self.check_controller(name or params["controller"])
        s = design.scalars
        K = self.printed["K"] if params["gains"] == "printed" else design.matrices["K"]
        gain = UnitVectorGain(s["kappa"], s["f_max"], s["a_max"])
        return TrackingIsm(
            self.reference(params),
            K,
            design.matrices["A0"],
            u0max=design.matrices["u0max"],
            gain=gain,
            dt=params["dt"],
            mode=name,
            eps=params["eps"],
        )

    def run(self, design, params, x0=None, *, controller=None, disturbance=None):
        """One run: compiled for a law given by name and the case's slips, else the generic engine.

        The compiled path is :meth:`ccbook.methods.ism.unit_vector.TrackingIsm.simulate`; a controller
        or disturbance object goes through :func:`ccbook.sim.engine.simulate` (same record).
        """
        if not (controller is None or isinstance(controller, str)) or disturbance is not None:
            return super().run(design, params, x0, controller=controller, disturbance=disturbance)
        law = self.controller(design, params, controller)
        start = params[self.start] if x0 is None else x0
        slips = self.disturbance(params, design)
        return law.simulate(
            self.plant(params), start, t_final=params["t_final"], dt=params["dt"], disturbance=slips
        )

    def disturbance(self, params, design: Design | None = None):
        """The applied slips: the printed d1 = 0.01 cos t + 0.01, d2 = 0.02 sin t + 0.01, or the extremes."""
        if params["slip"] == "extreme":
            return ExtremeSlip(params["d_max"])
        return Sinusoid([0.01, 0.02], [1.0, 1.0], bias=[0.01, 0.01], phase=[math.pi / 2, 0.0])

    def falsify_model(self, params, design: Design):
        """The hook of :mod:`ccbook.falsification` (see :mod:`ccbook.cases.umr_batch`)."""
        return umr_model(self, params, design)

    def simulate(self, params, controller=None, design=None):
        """Run; metrics with ``rms`` = {e_theta [deg], e_xy [m]} (means over the run, as Tables 2-3)."""
        design = design or self.design(params)
        traj = self.run(design, params, controller=controller)
        out = metrics(traj, u_max=(params["v_max"], params["omega_max"]))
        xb, yb = self.walls(params)
        out["max_constraint"] = float(
            max(np.max(np.abs(traj.x[:, 0])) / xb[1], np.max(np.abs(traj.x[:, 1])) / yb[1])
        )
        table = run_table(traj)
        out["rms"] = {"e_theta": table["e_theta"][2], "e_xy": table["e_xy"][2]}
        out["table"] = table
        out["certified"] = design.certified
        return traj, out


class UmrLemniscate(UmrCase):
    """Section 7.5.1: the lemniscate x_d = cos ω0t, y_d = sin 2ω0t in the box |x|, |y| ≤ 1.5."""

    name = "umr-lemniscate"
    title = "Unicycle tracking with the unit-vector ISM: lemniscate (section 7.5.1)"
    printed = LEMNISCATE
    reference_class = Lemniscate
    params = _params(LEMNISCATE, (1.5, 1.5), (1.0, -0.002, math.pi / 2 - 0.01))
    figure_names = ("fig33", "fig34", "fig35", "fig36", "fig37")


class UmrSine(UmrCase):
    """Section 7.5.2: the sine x_d = ω0t, y_d = sin 2ω0t in the hallway |y| ≤ 1 (x not constrained)."""

    name = "umr-sine"
    title = "Unicycle tracking with the unit-vector ISM: sine (section 7.5.2)"
    printed = SINE
    reference_class = Sine
    params = _params(SINE, (100.0, 1.1), (0.0, -0.002, math.atan2(0.3, 0.15) - 0.01))
    figure_names = ("fig38", "fig39", "fig40", "fig41")
