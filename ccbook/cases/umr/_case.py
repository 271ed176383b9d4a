"""Cases ``umr-lemniscate`` and ``umr-sine`` (section 7.5): unicycle tracking with the unit-vector ISM.

One class, :class:`UmrCase`, holds everything; the two cases differ only in the reference, the
workspace, the initial pose and the printed numbers. The defaults are the workbook's **certified
setting**, with the discontinuous law (109) that Theorem 4's proof covers (the boundary layer (116)
is solved, not certified: hypothesis ``applied_law``); :meth:`UmrCase.thesis_setting` gives the
overrides of the thesis's setting (printed d_max = 0.8, κ = 0.5, printed gains and shares, the
printed start, the law (116) of its experiments), which is not certified.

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

from ccbook.cases._base import Case
from ccbook.cases.umr import _view as view
from ccbook.cases.umr._batch import umr_model
from ccbook.cases.umr._params import case_params
from ccbook.cases.umr._slips import ExtremeSlip
from ccbook.lmi._record import Design
from ccbook.methods.ism._theorem4 import Theorem4Problem, budget, reference_data
from ccbook.methods.ism._unit_vector import MODES, TrackingIsm, UnitVectorGain
from ccbook.sim._disturbances import Sinusoid
from ccbook.sim._engine import metrics
from ccbook.sim._unicycle import Lemniscate, Sine, tracking_errors
from ccbook.sim.plants._unicycle import Unicycle
from ccbook.thesis.ch7 import BOUNDS, LEMNISCATE, SINE

__all__ = [
    "UmrCase",
    "UmrLemniscate",
    "UmrSine",
    "ExtremeSlip",
    "run_table",
]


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


class UmrCase(Case):
    """The unicycle tracking of section 7.5 for one reference (set by the subclasses)."""

    chapter = 7
    view = view
    #: the name Theorem 4's designs carry, for both references
    design_names = ("umr",)
    forms = ("valid", "thesis")
    controllers = MODES
    printed: dict = {}
    reference_class = Lemniscate
    #: the names of the figures, in the thesis's order
    figure_names: tuple[str, ...] = ()

    start = "pose0"

    def reference(self, setting: Mapping[str, Any]):
        """The reference curve (98) at the chosen speed ω0 (one object per ω0: it keeps its bounds)."""
        omega0 = setting["omega0"]
        return self.compiled(("reference", omega0), lambda: self.reference_class(omega0))

    def walls(self, setting: Mapping[str, Any]) -> tuple:
        """(x_bounds, y_bounds) of the workspace."""
        return (-setting["x_wall"], setting["x_wall"]), (-setting["y_wall"], setting["y_wall"])

    def reference_data(self, setting: Mapping[str, Any]) -> dict:
        """The reference's bounds within the walls and the wheel limits (InvalidInput if it breaks them)."""
        xb, yb = self.walls(setting)
        ref = self.reference(setting)
        return reference_data(
            ref, xb, yb, v_max=setting["v_max"], omega_max=setting["omega_max"], t_final=setting["t_final"]
        )

    def validate(self, values: Mapping[str, Any]) -> None:
        """The reference must respect the wheel limits and stay inside the workspace."""
        self.reference_data(values)

    def thesis_setting(self) -> dict:
        """Overrides that give the thesis's setting (printed numbers, printed start): not certified."""
        pr = self.printed
        over = {"d_max": BOUNDS["d_max"], "kappa": pr["kappa"], "pose0": pr["pose0"], "form": "thesis"}
        over["controller"] = "ism-continuous"  # Remark 8: the experiments of section 7.5 ran (116)
        over.update(gains="printed", y_wall=pr["y_bounds"][1])
        if math.isfinite(pr["x_bounds"][1]):
            over["x_wall"] = pr["x_bounds"][1]
        return over

    def initial_error(self, setting: Mapping[str, Any]) -> np.ndarray:
        """e(0) of (97) for the initial pose and the reference at t = 0."""
        return tracking_errors(np.asarray(setting["pose0"]), np.asarray(self.reference(setting)(0.0)[:3]))

    def _inputs(self, setting, form):
        xb, yb = self.walls(setting)
        pr = self.printed
        return dict(
            setting,
            x_bounds=xb,
            y_bounds=yb,
            u0max_printed=pr["u0max"],
            u_Imax_printed=pr["u_Imax"],
            a_max_printed=BOUNDS["A2_max"],
            xy=pr["xy"],
            form=form,
        )

    def problem_key(self, setting: Mapping[str, Any]) -> tuple:
        """Nothing besides the form: the design object keeps its compiled LMIs (a few).

        The valid form keeps one per structure (the bounds are Parameters); the printed form one per
        bound set, into which the reference speed ω0 enters through the reference's bounds.
        """
        return ()

    def build_problem(self, setting: Mapping[str, Any], form: str) -> Theorem4Problem:
        """The Theorem 4 design object of a form (each solve passes its reference)."""
        return Theorem4Problem(self.reference(setting), form)

    def solve_problem(self, problem, setting, *, form, solver) -> Design:
        """Theorem 4 at these parameters (see :mod:`ccbook.methods.ism._theorem4`)."""
        inputs, e0 = self._inputs(setting, form), self.initial_error(setting)
        return problem.solve(inputs, e0, solver, reference=self.reference(setting))

    def plant(self, setting: Mapping[str, Any]) -> Unicycle:
        """The kinematics (96) with the wheel limits inside the plant."""
        return Unicycle(u_max=(setting["v_max"], setting["omega_max"]))

    def _controller(self, design: Design, setting, name: str | None = None):
        """The tracking law (106) with the design's (or the printed) K."""
        name = self.check_controller(name or setting["controller"])
        s = design.scalars
        K = self.printed["K"] if setting["gains"] == "printed" else design.matrices["K"]
        gain = UnitVectorGain(s["kappa"], s["f_max"], s["a_max"])
        return TrackingIsm(
            self.reference(setting),
            K,
            design.matrices["A0"],
            u0max=design.matrices["u0max"],
            gain=gain,
            dt=setting["dt"],
            mode=name,
            eps=setting["eps"],
        )

    def disturbance(self, setting, design: Design | None = None):
        """The applied slips: the printed d1 = 0.01 cos t + 0.01, d2 = 0.02 sin t + 0.01, or the extremes."""
        if setting["slip"] == "extreme":
            return ExtremeSlip(setting["d_max"])
        return Sinusoid([0.01, 0.02], [1.0, 1.0], bias=[0.01, 0.01], phase=[math.pi / 2, 0.0])

    def _batch_model(self, setting, design):
        """The falsification hook (see :mod:`ccbook.cases.umr._batch`)."""
        return umr_model(self, setting, design)

    def _simulate(self, design, setting, controller):
        """Run; metrics with ``rms`` = {e_theta [deg], e_xy [m]} (means over the run, as Tables 2-3)."""
        traj = self._run(design, setting, controller=controller)
        out = metrics(traj, u_max=(setting["v_max"], setting["omega_max"]))
        xb, yb = self.walls(setting)
        out["max_constraint"] = float(
            max(np.max(np.abs(traj.x[:, 0])) / xb[1], np.max(np.abs(traj.x[:, 1])) / yb[1])
        )
        table = run_table(traj)
        out["rms"] = {"e_theta": table["e_theta"][2], "e_xy": table["e_xy"][2]}
        out["table"] = table
        out["certified"] = design.certified and controller == "ism"  # the law the certificate covers
        return traj, out

    def runs(self, setting=None) -> dict:
        """Design and run of the certified setting and of the thesis's setting, by label.

        Label → (setting, design, trajectory): what :meth:`figures` draws (``figures(data=runs)``).
        """
        base = self.parse(setting)
        out = {}
        for label, over in (("workbook (certified setting)", {}), ("thesis setting", self.thesis_setting())):
            p = self.parse(dict(base, **over))
            design = self.design(p)
            out[label] = (p, design, self._run(design, p))
        return out

    def figure_data(self, setting) -> dict:
        """:meth:`runs`."""
        return self.runs(setting)

    def _figures(self, data) -> dict:
        """Counterparts of Figures 33-37 (lemniscate) or 38-41 (sine), name → Figure."""
        return view.figures(data, self.figure_names, self.title, self.reference_class, self.printed)

    def explore_summary(self, setting) -> str:
        """Theorem 4's budget chain at this setting (no solve): where the certificate ends, and why (HTML)."""
        setting = self.parse(setting)
        chain = budget(setting, self.reference_data(setting))
        e0 = float(np.linalg.norm(self.initial_error(setting)))
        return view.budget_html(chain, e0, setting["kappa"])

    def compute(self, setting) -> dict:
        """Design (re-solved), the run of the selected controller and the reference it tracks."""
        design = self.design(setting)
        traj = self._run(design, setting)
        return {"design": design, "setting": setting, "reference": self.reference(setting), "traj": traj}

    def _explore_figure(self, fig, setting):
        return view.explore_figure(fig)


class UmrLemniscate(UmrCase):
    """Section 7.5.1: the lemniscate x_d = cos ω0t, y_d = sin 2ω0t in the box |x|, |y| ≤ 1.5."""

    name = "umr-lemniscate"
    title = "Unicycle tracking with the unit-vector ISM: lemniscate (section 7.5.1)"
    printed = LEMNISCATE
    reference_class = Lemniscate
    params = case_params(LEMNISCATE, (1.5, 1.5), (1.0, -0.002, math.pi / 2 - 0.01))
    figure_names = ("fig33", "fig34", "fig35", "fig36", "fig37")


class UmrSine(UmrCase):
    """Section 7.5.2: the sine x_d = ω0t, y_d = sin 2ω0t in the hallway |y| ≤ 1 (x not constrained)."""

    name = "umr-sine"
    title = "Unicycle tracking with the unit-vector ISM: sine (section 7.5.2)"
    printed = SINE
    reference_class = Sine
    params = case_params(SINE, (100.0, 1.1), (0.0, -0.002, math.atan2(0.3, 0.15) - 0.01))
    figure_names = ("fig38", "fig39", "fig40", "fig41")
