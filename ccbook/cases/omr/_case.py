"""Case ``omr`` (chapter 6, sections 6.2–6.4): the chapter-3 design per axis of the OMR (90)–(95).

The full robot (91a) is simulated (Coriolis coupling included); the design sees the decoupled
subsystems (93), ż_j = (Ā_j + Δ̄_j) z_j + B̄_j(σ(τ_j) + w̃_j) + F r_j, where w̃_1 = −k θ̇ ẏ + w1 and
w̃_2 = k θ̇ ẋ + w2 carry the Coriolis terms. x and y are equal subsystems and share one design. The
coefficient k is 2·a2 as (90) prints it (the default, ``coriolis="eq90"``) or a2 as (91) and (93) use
it (``"eq91"``); the plant and the bound follow the same reading.

The perturbation bound of the xy design is w̄ = w̄_ext + k v_c ω_c (:meth:`OmrModel.coriolis_bound`):
it holds only while |ẋ|, |ẏ| ≤ v_c and |θ̇| ≤ ω_c. The design therefore states the hypothesis
``coriolis_bound``: the largest |q̇| over ℰ(R_xy) times the largest |θ̇| over ℰ(R_θ) is at most
v_c ω_c. Each trajectory starting in the safe sets stays in them as long as the bound holds
(Theorem 1 for each axis), and the bound holds as long as they stay: by continuity, for all time.
With v_c, ω_c below what the safe sets allow, the argument breaks and the design is not certified.

The reference is time-varying; the LMIs (23) bound V̇ for any |r(t)| ≤ r̄, so ℰ(R) stays invariant
with r̄ = sup |r_j| (exact convergence of e_j needs r constant between the steps).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.cases._base import Case
from ccbook.cases.omr import _view as view
from ccbook.cases.omr._batch import omr_model
from ccbook.cases.omr._hypotheses import coupling_checks
from ccbook.cases.omr._params import PARAMS
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.methods.ism._decoupled import combine, part
from ccbook.methods.ism._law import IsmController
from ccbook.methods.ism._theorem1 import Theorem1Problem
from ccbook.sim._decoupled import Decoupled
from ccbook.sim._engine import metrics
from ccbook.sim.plants._omr import AXES, OmrModel, OmrPlant
from ccbook.sim.plants._omr_signals import OmrPerturbation, TanhSteps
from ccbook.thesis import ch6

__all__ = ["OmrCase"]

_AXIS_GROUP = {"x": "xy", "y": "xy", "theta": "theta"}
_UNCERTAINTY = (np.array([[0.0], [1.0], [0.0]]), np.array([[0.0, 1.0, 0.0]]))  # Δ̄ = e2 Δ_c e2ᵀ


class OmrCase(Case):
    """The OMR of section 6.4 under three decoupled ISM controllers (14)."""

    name = "omr"
    chapter = 6
    view = view
    title = "ISM per axis: tracking with the constrained omnidirectional robot (sections 6.2–6.4)"
    forms = ("valid", "thesis")
    controllers = ("ism", "ism-continuous", "linear")
    params = PARAMS

    def __init__(self):
        self.model = OmrModel(**ch6.table1())

    # parameters -------------------------------------------------------------------------------
    def references(self, setting: Mapping[str, Any]) -> tuple[TanhSteps, TanhSteps, TanhSteps]:
        """r1, r2, r3 of section 6.4 for the amplitude and timing in ``setting``."""
        steps = ch6.REFERENCE["steps"]
        return tuple(
            TanhSteps(setting["ref_amp"], setting["ref_omega"], setting["ref_phi"], steps=steps[axis])
            for axis in ("x", "y", "theta")
        )

    def validate(self, values: Mapping[str, Any]) -> None:
        """References and initial pose inside the workspace (92)."""
        refs = self.references(values)
        for axis, ref, limit in zip(
            ("x", "y", "θ"), refs, (values["x_max"], values["x_max"], values["theta_max"])
        ):
            if ref.bound() >= limit:
                raise InvalidInput(
                    "ref_amp",
                    values["ref_amp"],
                    f"r_{axis} reaches {ref.bound():.4g}, outside the workspace bound {limit:.4g} (92)",
                )
        limits = (values["x_max"], values["x_max"], values["theta_max"])
        if any(abs(q) >= lim for q, lim in zip(values["z0"], limits)):
            raise InvalidInput(
                "z0", values["z0"], f"must lie inside |x|, |y| < {limits[0]:g}, |θ| < {limits[2]:.4g}"
            )

    def polytope(self, setting: Mapping[str, Any], group: str) -> Polytope:
        """𝒫 of (95) for one design group, in z = (q, q̇, x_r)."""
        if group == "xy":
            return Polytope.box((setting["x_max"], setting["v_max"], setting["xr_max"]))
        return Polytope.box((setting["theta_max"], setting["omega_max"], setting["xr_max"]))

    def constraints(self, setting: Mapping[str, Any]) -> Polytope:
        """All faces of (92) (and x_r) in the plant state of :class:`OmrPlant`."""
        faces = [self.polytope(setting, _AXIS_GROUP[axis]).b for axis in ("x", "y", "theta")]
        b = np.zeros((sum(f.shape[0] for f in faces), 9))
        row = 0
        for j, f in enumerate(faces):
            b[row : row + f.shape[0], 3 * j : 3 * j + 3] = f
            row += f.shape[0]
        return Polytope(b)

    def group_data(self, setting: Mapping[str, Any], group: str) -> dict[str, Any]:
        """u_max, w̄, δ̄, r̄, α, τ_Imax and z(0) of one design group (the numbers Lemma 4 and 5 see)."""
        refs = self.references(setting)
        x0, y0, th0 = setting["z0"]
        if group == "xy":
            w_bar = setting["w_bar_xy"] + self.model.coriolis_bound(
                setting["v_c"], setting["omega_c"], setting["coriolis"]
            )
            c, r_bar, z0 = (
                self.model.c_xy,
                max(refs[0].bound(), refs[1].bound()),
                (max(abs(x0), abs(y0)), 0, 0),
            )
        else:
            w_bar, c, r_bar, z0 = (
                setting["w_bar_theta"],
                self.model.c_theta,
                refs[2].bound(),
                (abs(th0), 0, 0),
            )
        return {
            "u_max": setting[f"tau_max_{group}"],
            "w_bar": w_bar,
            "delta_bar": setting["delta_I"] * c,
            "r": r_bar,  # r̄ = 0 (ref_amp = 0) is floored by Theorem1Problem.design_reference
            "alpha": setting[f"alpha_{group}"],
            "u_Imax": setting[f"tau_Imax_{group}"],
            "z0": z0,
        }

    # design -----------------------------------------------------------------------------------
    def problem_key(self, setting: Mapping[str, Any]) -> tuple:
        """The two polytopes (95): they are constants of the compiled LMIs."""
        return tuple(tuple(self.polytope(setting, g).b.ravel()) for g in ("xy", "theta"))

    def build_problem(self, setting: Mapping[str, Any], form: str) -> dict[str, Theorem1Problem]:
        """One compiled chapter-3 design per group (kept by :meth:`Case.problem`)."""
        out = {}
        for group in ("xy", "theta"):
            A, B, C = self.model.subsystem("x" if group == "xy" else "theta")
            out[group] = Theorem1Problem(
                A,
                B,
                C,
                polytope=self.polytope(setting, group),
                uncertainty=_UNCERTAINTY,
                form=form,
                name=f"omr-{group}",
            )
        return out

    def designer(self, setting: Mapping[str, Any], group: str, form: str | None = None) -> Theorem1Problem:
        """The compiled design of one group, ``"xy"`` or ``"theta"``."""
        return self.problem(setting, form)[group]

    def solve_problem(self, problem, setting: Mapping[str, Any], *, form: str, solver: str) -> Design:
        """Solve both groups (Theorem 1 each) and add the hypotheses across axes."""
        designs = {}
        for group, designer in problem.items():
            d = self.group_data(setting, group)
            designs[group] = designer.solve(
                d["u_max"],
                d["w_bar"],
                d["delta_bar"],
                r=d["r"],
                alpha=d["alpha"],
                gamma=setting["gamma"],
                z0=d["z0"],
                split=setting["split"],
                u_Imax=d["u_Imax"],
                solver=solver,
            )
        checks = coupling_checks(self.model, setting, designs)
        return combine(self.name, form, designs, checks=checks, params=setting)

    # simulation -------------------------------------------------------------------------------
    def law_arguments(self, design: Design, setting, name: str, axis: str) -> dict[str, Any]:
        """The arguments of the law (14) of one axis: x and y with the xy gains, θ with its own."""
        group = _AXIS_GROUP[axis]
        d = self.designer(setting, group, design.form)
        return dict(
            K=design.matrices[f"K_{group}"],
            G=d.G,
            Abar=d.Abar,
            Bbar=d.Bbar,
            F=d.F,
            r=0.0,
            gain=d.gain(part(design, group)),
            u0max=design.scalars[f"u0max_{group}"],
            dt=setting["dt"],
            mode=name,
            tau=setting["tau"],
        )

    def _controller(self, design: Design, setting, name: str | None = None) -> Decoupled:
        """Three laws (14) side by side, one per axis (x and y with the xy gains), as one law."""
        name = self.check_controller(name)
        laws = [IsmController(**self.law_arguments(design, setting, name, axis)) for axis in AXES]
        return Decoupled(laws, (3, 3, 3), AXES)

    def plant(self, setting: Mapping[str, Any]) -> OmrPlant:
        """The full robot (91a) with the references and the actuator limits."""
        tau = (setting["tau_max_xy"], setting["tau_max_xy"], setting["tau_max_theta"])
        return OmrPlant(
            self.model,
            self.references(setting),
            tau,
            delta_I=setting["delta_I"],
            coriolis=setting["coriolis"],
        )

    def disturbance(self, setting: Mapping[str, Any], design: Design | None = None) -> OmrPerturbation:
        """w1, w2, w3 of section 6.4, scaled by ``w_scale``."""
        return OmrPerturbation(ch6.PERTURBATION.values(), setting["w_scale"])

    def initial_state(self, setting) -> tuple[float, ...]:
        """The plant state at the pose ``setting["z0"]``: velocities and x_r at 0, shape (9,)."""
        px, py, pt = setting["z0"]
        return (px, 0.0, 0.0, py, 0.0, 0.0, pt, 0.0, 0.0)

    def _run(self, design, setting, x0=None, *, controller=None, disturbance=None):
        """One closed-loop run from the pose ``setting["z0"]`` (or a full 9-state ``x0``).

        As :meth:`Case._run` (through :func:`ccbook.loops.simulate`, compiled when every object has
        a kernel); the signals ``s[j]``, ``u_0[j]``, ``u_I[j]`` of the three laws are recorded.
        """
        x0 = self.initial_state(setting) if x0 is None else x0
        return super()._run(design, setting, x0, controller=controller, disturbance=disturbance)

    def _batch_model(self, setting, design):
        """The falsification hook (:func:`ccbook.cases.omr._batch.omr_model`)."""
        return omr_model(self, setting, design)

    def errors(self, traj, setting) -> np.ndarray:
        """e_j = r_j − q_j, shape (N, 3)."""
        refs = self.references(setting)
        return np.column_stack([ref.values(traj.t) - traj.x[:, 3 * j] for j, ref in enumerate(refs)])

    def _simulate(self, design, setting, controller):
        """Run from z(0); ``rms``: run means of ‖(e_x, e_y)‖ [m] and |e_θ| [rad] (as Tables 2–4)."""
        traj = self._run(design, setting, controller=controller)
        err = self.errors(traj, setting)
        tau = [setting["tau_max_xy"], setting["tau_max_xy"], setting["tau_max_theta"]]
        out = metrics(traj, self.constraints(setting), tau, error=err)
        out["rms"] = {
            "e_xy": float(np.mean(np.hypot(err[:, 0], err[:, 1]))),
            "e_theta": float(np.mean(np.abs(err[:, 2]))),
        }
        out["max_level"] = {
            axis: float(
                np.max(_levels(traj.x[:, 3 * j : 3 * j + 3], design.matrices[f"R_{_AXIS_GROUP[axis]}"]))
            )
            for j, axis in enumerate(("x", "y", "theta"))
        }
        out["certified"] = design.certified and controller == "ism"  # the law the certificate covers
        return traj, out

    def compute(self, setting) -> dict:
        """Design, the run of the selected controller and its tracking errors."""
        design = self.design(setting)
        traj = self._run(design, setting, controller=setting["controller"])
        return dict(self._frame(setting), design=design, traj=traj, errors=self.errors(traj, setting))

    def _frame(self, setting) -> dict:
        """What the drawings need besides the run: the setting, references, workspace and group boxes."""
        groups = {g: self.polytope(setting, g) for g in ("xy", "theta")}
        return {
            "setting": setting,
            "refs": self.references(setting),
            "box": self.constraints(setting),
            "groups": groups,
        }

    def _explore_figure(self, fig, setting):
        return view.explore_figure(fig)

    def figure_data(self, setting) -> dict:
        """The default (valid, certified) design and the run of the selected controller, with its signals."""
        design = self.design(setting)
        return dict(
            self._frame(setting),
            design=design,
            traj=self._run(design, setting, controller=setting["controller"]),
        )


def _levels(z: np.ndarray, R: np.ndarray) -> np.ndarray:
    return np.einsum("ij,jk,ik->i", z, R, z)
