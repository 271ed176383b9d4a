"""Case ``omr`` (chapter 6, sections 6.2–6.4): the chapter-3 design per axis of the OMR (90)–(95).

The full robot (91a) is simulated (Coriolis coupling included); the design sees the decoupled
subsystems (93), ż_j = (Ā_j + Δ̄_j) z_j + B̄_j(σ(τ_j) + w̃_j) + F r_j, where w̃_1 = −a2 θ̇ ẏ + w1 and
w̃_2 = a2 θ̇ ẋ + w2 carry the Coriolis terms. x and y are equal subsystems and share one design.

The perturbation bound of the xy design is w̄ = w̄_ext + a2 v_c ω_c (:meth:`OmrModel.coriolis_bound`):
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

from ccbook.cases.base import Case, Param
from ccbook.cases.omr.batch import omr_model
from ccbook.cases.omr.hypotheses import coupling_checks
from ccbook.cases.omr.view import OmrViews
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design
from ccbook.methods.ism.decoupled import combine, part
from ccbook.methods.ism.law import IsmController
from ccbook.methods.ism.theorem1 import IsmDesign
from ccbook.sim.decoupled import Decoupled
from ccbook.sim.engine import metrics, simulate
from ccbook.sim.omr import AXES, OmrModel, OmrPerturbation, OmrPlant, TanhSteps
from ccbook.thesis import ch6

__all__ = ["OmrCase"]

_PI = float(np.pi)
_AXIS_GROUP = {"x": "xy", "y": "xy", "theta": "theta"}
_UNCERTAINTY = (np.array([[0.0], [1.0], [0.0]]), np.array([[0.0, 1.0, 0.0]]))  # Δ̄ = e2 Δ_c e2ᵀ


class OmrCase(OmrViews, Case):
    """The OMR of section 6.4 under three decoupled ISM controllers (14)."""

    name = "omr"
    chapter = 6
    title = "ISM per axis: tracking with the constrained omnidirectional robot (sections 6.2–6.4)"
    forms = ("valid", "thesis")
    controllers = ("ism", "ism-continuous", "linear")
    params = (
        Param("x_max", 1.8, "workspace |x|, |y| ≤ x_max [m] (92)", low=0.0, slider=(0.8, 3.0, 0.05)),
        Param("v_max", 3.0, "|ẋ|, |ẏ| ≤ v_max [m/s] (92)", low=0.0, slider=(0.5, 6.0, 0.1)),
        Param("theta_max", _PI, "|θ| ≤ θ_max [rad] (92)", low=0.0),
        Param("omega_max", 3 * _PI, "|θ̇| ≤ ω_max [rad/s] (92)", low=0.0, slider=(2.0, 20.0, 0.1)),
        Param("xr_max", 5.0, "|x_r| ≤ xr_max (a face the thesis does not print)", low=0.0),
        Param("v_c", 3.0, "|q̇| behind the Coriolis bound a2·v_c·ω_c [m/s]", low=0.0, slider=(0.5, 6.0, 0.1)),
        Param("omega_c", 3 * _PI, "|θ̇| behind the Coriolis bound [rad/s]", low=0.0, closed=True),
        Param("w_bar_xy", 2.0, "bound of |w1|, |w2| [N]; the Coriolis bound is added", low=0.0, closed=True),
        Param("w_bar_theta", 3.0, "design bound of |w3| [N m]", low=0.0, closed=True),
        Param(
            "w_scale", 1.0, "applied w = w_scale·(w1, w2, w3)", low=0.0, closed=True, slider=(0.0, 2.0, 0.05)
        ),
        Param(
            "delta_I",
            0.05,
            "damping uncertainty δ_I (93)",
            low=0.0,
            closed=True,
            high=1.0,
            slider=(0.0, 0.1, 0.005),
        ),
        Param("alpha_xy", ch6.DESIGN["xy"]["alpha"], "α of (19), x and y", low=0.0),
        Param("alpha_theta", ch6.DESIGN["theta"]["alpha"], "α of (19), θ", low=0.0),
        Param("tau_max_xy", ch6.DESIGN["xy"]["tau_max"], "|τ1|, |τ2| ≤ τ_max [N]", low=0.0),
        Param("tau_max_theta", ch6.DESIGN["theta"]["tau_max"], "|τ3| ≤ τ_max [N m]", low=0.0),
        Param("tau_Imax_xy", ch6.DESIGN["xy"]["tau_Imax"], "τ_Imax of the ISM part, x and y", low=0.0),
        Param("tau_Imax_theta", ch6.DESIGN["theta"]["tau_Imax"], "τ_Imax of the ISM part, θ", low=0.0),
        Param("split", "fixed", "τ_Imax as printed, or the a-priori split", choices=("fixed", "corrected")),
        Param("gamma", 3.0, "γ of (23a) (the thesis prints 100)", low=0.0, slider=(0.3, 10.0, 0.1)),
        Param("ref_amp", ch6.REFERENCE["amplitude"], "amplitude A of r1, r2, r3 [m, rad]"),
        Param("ref_omega", ch6.REFERENCE["omega"], "ω of the tanh steps", low=0.0, slider=(1.0, 40.0, 1.0)),
        Param("ref_phi", ch6.REFERENCE["phi"], "ϕ of the tanh steps (step k at kϕ/ω)", low=0.0, closed=True),
        Param("z0", (1.0, 1.0, 2.2), "initial (x, y, θ); velocities and x_r start at 0"),
        Param("form", "valid", "LMI form", choices=("valid", "thesis"), toggle=True),
        Param("controller", "ism", "controller simulated", choices=("ism", "ism-continuous", "linear")),
        Param("tau", 0.02, "τ of the continuous ISM (25)", low=0.0),
        Param("t_final", 70.0, "simulated time [s] (the last step of r1 is at 6ϕ/ω = 60 s)", low=0.0),
        Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.01),
    )
    bench_settings = ({"gamma": 3.0, "delta_I": 0.05}, {"gamma": 2.5, "delta_I": 0.04})
    bench_targets = {"cycle_ms": 200.0}

    def __init__(self):
        self.model = OmrModel(**ch6.table1())

    # parameters -------------------------------------------------------------------------------
    def references(self, params: Mapping[str, Any]) -> tuple[TanhSteps, TanhSteps, TanhSteps]:
        """r1, r2, r3 of section 6.4 for the amplitude and timing in ``params``."""
        steps = ch6.REFERENCE["steps"]
        return tuple(
            TanhSteps(params["ref_amp"], params["ref_omega"], params["ref_phi"], steps=steps[axis])
            for axis in ("x", "y", "theta")
        )

    def validate(self, params: Mapping[str, Any]) -> None:
        """References and initial pose inside the workspace (92)."""
        refs = self.references(params)
        for axis, ref, limit in zip(
            ("x", "y", "θ"), refs, (params["x_max"], params["x_max"], params["theta_max"])
        ):
            if ref.bound() >= limit:
                raise InvalidInput(
                    "ref_amp",
                    params["ref_amp"],
                    f"r_{axis} reaches {ref.bound():.4g}, outside the workspace bound {limit:.4g} (92)",
                )
        limits = (params["x_max"], params["x_max"], params["theta_max"])
        if any(abs(q) >= lim for q, lim in zip(params["z0"], limits)):
            raise InvalidInput(
                "z0", params["z0"], f"must lie inside |x|, |y| < {limits[0]:g}, |θ| < {limits[2]:.4g}"
            )

    def polytope(self, params: Mapping[str, Any], group: str) -> Polytope:
        """𝒫 of (95) for one design group, in z = (q, q̇, x_r)."""
        if group == "xy":
            return Polytope.box((params["x_max"], params["v_max"], params["xr_max"]))
        return Polytope.box((params["theta_max"], params["omega_max"], params["xr_max"]))

    def constraints(self, params: Mapping[str, Any]) -> Polytope:
        """All faces of (92) (and x_r) in the plant state of :class:`OmrPlant`."""
        faces = [self.polytope(params, _AXIS_GROUP[axis]).b for axis in ("x", "y", "theta")]
        b = np.zeros((sum(f.shape[0] for f in faces), 9))
        row = 0
        for j, f in enumerate(faces):
            b[row : row + f.shape[0], 3 * j : 3 * j + 3] = f
            row += f.shape[0]
        return Polytope(b)

    def group_data(self, params: Mapping[str, Any], group: str) -> dict[str, Any]:
        """u_max, w̄, δ̄, r̄, α, τ_Imax and z(0) of one design group (the numbers Lemma 4 and 5 see)."""
        refs = self.references(params)
        x0, y0, th0 = params["z0"]
        if group == "xy":
            w_bar = params["w_bar_xy"] + self.model.coriolis_bound(params["v_c"], params["omega_c"])
            c, r_bar, z0 = (
                self.model.c_xy,
                max(refs[0].bound(), refs[1].bound()),
                (max(abs(x0), abs(y0)), 0, 0),
            )
        else:
            w_bar, c, r_bar, z0 = params["w_bar_theta"], self.model.c_theta, refs[2].bound(), (abs(th0), 0, 0)
        return {
            "u_max": params[f"tau_max_{group}"],
            "w_bar": w_bar,
            "delta_bar": params["delta_I"] * c,
            "r": r_bar,
            "alpha": params[f"alpha_{group}"],
            "u_Imax": params[f"tau_Imax_{group}"],
            "z0": z0,
        }

    # design -----------------------------------------------------------------------------------
    def problem_key(self, params: Mapping[str, Any]) -> tuple:
        """The two polytopes (95): they are constants of the compiled LMIs."""
        return tuple(tuple(self.polytope(params, g).b.ravel()) for g in ("xy", "theta"))

    def build_problem(self, params: Mapping[str, Any], form: str) -> dict[str, IsmDesign]:
        """One compiled chapter-3 design per group (kept by :meth:`Case.problem`)."""
        out = {}
        for group in ("xy", "theta"):
            A, B, C = self.model.subsystem("x" if group == "xy" else "theta")
            out[group] = IsmDesign(
                A, B, C, polytope=self.polytope(params, group), uncertainty=_UNCERTAINTY, form=form,
                name=f"omr-{group}",
            )  # fmt: skip
        return out

    def designer(self, params: Mapping[str, Any], group: str, form: str | None = None) -> IsmDesign:
        """The compiled design of one group, ``"xy"`` or ``"theta"``."""
        return self.problem(params, form)[group]

    def solve_problem(self, problem, params: Mapping[str, Any], *, form: str, solver: str) -> Design:
        """Solve both groups (Theorem 1 each) and add the hypotheses across axes."""
        designs = {}
        for group, designer in problem.items():
            d = self.group_data(params, group)
            designs[group] = designer.solve(
                d["u_max"], d["w_bar"], d["delta_bar"], r=d["r"], alpha=d["alpha"], gamma=params["gamma"],
                z0=d["z0"], split=params["split"], u_Imax=d["u_Imax"], solver=solver,
            )  # fmt: skip
        checks = coupling_checks(self.model, params, designs)
        return combine(self.name, form, designs, checks=checks, params=params)

    # simulation -------------------------------------------------------------------------------
    def law_arguments(self, design: Design, params, name: str, axis: str) -> dict[str, Any]:
        """The arguments of the law (14) of one axis: x and y with the xy gains, θ with its own."""
        group = _AXIS_GROUP[axis]
        d = self.designer(params, group, design.form)
        return dict(
            K=design.matrices[f"K_{group}"], G=d.G, Abar=d.Abar, Bbar=d.Bbar, F=d.F, r=0.0,
            gain=d.gain(part(design, group)), u0max=design.scalars[f"u0max_{group}"], dt=params["dt"],
            mode=name, tau=params["tau"],
        )  # fmt: skip

    def controller(
        self, design: Design, params, name: str | None = None, *, record: bool = True
    ) -> Decoupled:
        """Three laws (14) side by side, the reference objects (``record``: expose their signals)."""
        name = self.check_controller(name)
        laws = [IsmController(**self.law_arguments(design, params, name, axis)) for axis in AXES]
        return Decoupled(laws, (3, 3, 3), AXES, record=record)

    def plant(self, params: Mapping[str, Any]) -> OmrPlant:
        """The full robot (91a) with the references and the actuator limits."""
        tau = (params["tau_max_xy"], params["tau_max_xy"], params["tau_max_theta"])
        return OmrPlant(self.model, self.references(params), tau, delta_I=params["delta_I"])

    def disturbance(self, params: Mapping[str, Any], design: Design | None = None) -> OmrPerturbation:
        """w1, w2, w3 of section 6.4, scaled by ``w_scale``."""
        return OmrPerturbation(ch6.PERTURBATION.values(), params["w_scale"])

    def initial_state(self, params) -> tuple[float, ...]:
        """The plant state at the pose ``params["z0"]``: velocities and x_r at 0, shape (9,)."""
        px, py, pt = params["z0"]
        return (px, 0.0, 0.0, py, 0.0, 0.0, pt, 0.0, 0.0)

    def run(self, design, params, x0=None, *, controller=None, disturbance=None, record: bool = True):
        """One closed-loop run from the pose ``params["z0"]`` (or a full 9-state ``x0``).

        The case's own controller (a name or None) and disturbance (None) run through the compiled
        loop of :mod:`ccbook.cases.omr.compiled` (``record``: with the laws' signals); a controller
        or disturbance object runs through the generic engine :func:`ccbook.sim.engine.simulate`.
        """
        x0 = self.initial_state(params) if x0 is None else x0
        own = controller is None or isinstance(controller, str)
        w = self.disturbance(params, design) if disturbance is None else disturbance
        kw = {"t_final": params["t_final"], "dt": params["dt"], "disturbance": w}
        if own and disturbance is None:
            from ccbook.cases.omr.compiled import run_compiled
            from ccbook.methods.ism.law_kernel import ism_coefficients

            name = self.check_controller(controller)
            laws = [ism_coefficients(**self.law_arguments(design, params, name, axis)) for axis in AXES]
            return run_compiled(self.plant(params), np.array(laws), x0, record=record, **kw)
        law = self.controller(design, params, controller, record=record) if own else controller
        return simulate(self.plant(params), law, x0, **kw)

    def bench_extra(self, settings, runs: int) -> dict[str, float]:
        """The 70 s run, compiled and through the engine; numba's compile and load times."""
        from ccbook.cases.omr.bench import omr_bench

        return omr_bench(self, settings, runs)

    def falsify_model(self, params: Mapping[str, Any], design: Design):
        """The hook of :mod:`ccbook.studies.falsification` (:func:`ccbook.cases.omr.batch.omr_model`)."""
        return omr_model(self, params, design)

    def errors(self, traj, params) -> np.ndarray:
        """e_j = r_j − q_j, shape (N, 3)."""
        refs = self.references(params)
        return np.column_stack([ref.values(traj.t) - traj.x[:, 3 * j] for j, ref in enumerate(refs)])

    def simulate(self, params, controller=None, design=None):
        """Run from z(0); ``rms``: run means of ‖(e_x, e_y)‖ [m] and |e_θ| [rad] (as Tables 2–4)."""
        params = self.parse(params)
        name = self.check_controller(controller or params["controller"])
        design = design or self.design(params)
        traj = self.run(design, params, controller=name)
        err = self.errors(traj, params)
        tau = [params["tau_max_xy"], params["tau_max_xy"], params["tau_max_theta"]]
        out = metrics(traj, self.constraints(params), tau, error=err)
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
        out["certified"] = design.certified
        return traj, out


def _levels(z: np.ndarray, R: np.ndarray) -> np.ndarray:
    return np.einsum("ij,jk,ik->i", z, R, z)
