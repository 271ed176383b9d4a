"""The unicycle's error dynamics (119) as Theorem 3's data (chapter 8, section 8.4: case ``umr-et``).

The derived setting (:func:`tracking_setting`): reference bounds → LPV vertices, D, τ limits and the
workspace faces (:mod:`ccbook.methods.sampled._tracking`), computed once per setting
(:class:`SettingCache`) and passed down to the compiled chain (:func:`tracking_problem`) and its data
(:func:`tracking_data`). The thesis form (``form="thesis"``) uses the printed A0 (117a) with the shift
A0 + A_max I, X1·D in (70a), the printed τ limits, the faces |e2|, |e3| ≤ xy-bar of (102) and the printed
(72), (79); it is judged by the same valid checks.

The chain runs Lemmas 8 and 9 side by side, Lemma 8 scaled (ℰ(R) of the robot is small, R large), and
Lemma 9's Algorithm 5.2 on the fixed grid h_min + k·tol (:mod:`ccbook.methods.sampled._algorithm52`): cold
by default (``python -m ccbook design``), or from a previous h̄ (``start``, what the Explore panel passes)
in about two solves when h̄ moves little; both return a certified h̄ whose grid neighbour h̄ + tol fails,
the same one whenever the feasible periods form an interval. The valid Lemma 7 carries the extra channel
``hold_scale``·B of the saturated hold, whose drift the certificate checks.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from ccbook.core.sets import Polytope
from ccbook.methods.sampled._theorem3 import Theorem3Problem
from ccbook.methods.sampled._theorem3_data import ChainOptions, Theorem3Data
from ccbook.methods.sampled._tracking import (
    E1,
    B,
    TrackingModel,
    disc_faces,
    tracking_model,
    virtual_limits,
    workspace_radius,
)
from ccbook.methods.sampled._tracking_checks import certificate
from ccbook.sim._unicycle import Lemniscate, tracking_errors
from ccbook.thesis import ch8

__all__ = [
    "SETTING_KEYS",
    "TrackingSetting",
    "tracking_setting",
    "SettingCache",
    "tracking_problem",
    "tracking_data",
]

#: Sides of the polygon that stands for the workspace disc in (70e).
SIDES = 8
#: The parameters the derived setting depends on (and is kept under).
SETTING_KEYS = ("omega0", "t_final", "x_max", "y_max", "v_max", "omega_max", "e1_bar", "d_max", "pose0")
#: The setting a design records.
PARAMS = ("h_min", "omega0", "v_max", "omega_max", "d_max", "rho", "kappa1", "gamma2", "kappa2", "gamma3")
#: How the chain runs for the robot (module notes).
OPTIONS = ChainOptions(parallel=True, search="grid", scaled_lemma8=True)


@dataclass(frozen=True)
class TrackingSetting:
    """What the LMIs need, derived from the case parameters once (both forms share it).

    Attributes
    ----------
    reference : Lemniscate
    bounds : dict
        The reference's bounds (:meth:`ccbook.sim._unicycle.Lemniscate.bounds`).
    radius : float
        The workspace radius r of ‖(e2, e3)‖.
    limits : ndarray (2,)
        The wheel-safe τ limits (ω_max − ω̄_d, v_max − v̄_d).
    model : TrackingModel
        The LPV description (104) on |e1| ≤ ē1, with D and w_max.
    e0 : ndarray (3,)
        e(0) of (97).
    xy : float
        The printed face scale of (102): the workspace's width plus its height.
    """

    reference: Lemniscate
    bounds: Mapping[str, Any]
    radius: float
    limits: np.ndarray
    model: TrackingModel
    e0: np.ndarray
    xy: float

    def faces(self, form: str) -> Polytope:
        """The constraints on e: the workspace polygon (valid), or the faces of (102) as printed."""
        if form == "valid":
            return disc_faces(self.radius, SIDES)
        return Polytope(np.array([[0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]) / self.xy)


def tracking_setting(setting: Mapping[str, Any]) -> TrackingSetting:
    """The derived setting of ``setting``, the case parameters (only :data:`SETTING_KEYS` are read).

    Raises
    ------
    InvalidInput
        When the reference does not fit the workspace (``workspace``) or the wheels, or a bound is out of
        its range.
    """
    p = {k: setting[k] for k in SETTING_KEYS}
    ref = Lemniscate(p["omega0"])
    bounds = ref.bounds(p["t_final"])
    x_rng, y_rng = (-p["x_max"], p["x_max"]), (-p["y_max"], p["y_max"])
    radius = workspace_radius(bounds["x"], bounds["y"], x_range=x_rng, y_range=y_rng)
    lim = virtual_limits(p["v_max"], p["omega_max"], v_d_max=bounds["v_max"], omega_d_max=bounds["omega_max"])
    model = tracking_model(
        (bounds["v_min"], bounds["v_max"]), p["e1_bar"], p["omega_max"], v_max=p["v_max"], d_max=p["d_max"]
    )
    e0 = tracking_errors(np.asarray(p["pose0"]), ref.pose(np.array([0.0]))[0])
    xy = (x_rng[1] - x_rng[0]) + (y_rng[1] - y_rng[0])
    return TrackingSetting(ref, bounds, radius, lim, model, e0, xy)


class SettingCache:
    """:func:`tracking_setting` of the last values of :data:`SETTING_KEYS` asked for, computed once for them.

    A slider move asks for it when the parameters are checked, for the compiled problem's key and for the
    chain; it is computed on the first of these. The key and its setting are kept as one pair (one
    assignment), so a thread never reads the setting of another key.
    """

    def __init__(self):
        self._last: tuple[tuple, TrackingSetting] | None = None

    def __call__(self, setting: Mapping[str, Any]) -> TrackingSetting:
        """The derived setting of ``setting`` (raises as :func:`tracking_setting`)."""
        key, last = tuple(setting[k] for k in SETTING_KEYS), self._last
        if last is None or last[0] != key:
            last = self._last = (key, tracking_setting(setting))
        return last[1]


def tracking_problem(s: TrackingSetting, setting: Mapping[str, Any], form: str) -> Theorem3Problem:
    """Theorem 3's chain for the robot, compiled: D and the faces are constants of the LMIs.

    A new (ω_max, v_max) or workspace therefore compiles again (the case keeps the few used last). The case's
    ``input_bound`` adds Lemma 9's LMI |K2 e| ≤ τ_max on ℰ(P) (the exact check is made either way); the valid
    Lemma 7 carries the extra channel ``hold_scale``·B of the saturated hold
    (:mod:`ccbook.methods.sampled._tracking`).
    """
    valid = form == "valid"
    D = s.model.D
    return Theorem3Problem(
        E1 if valid else np.array(ch8.A0),  # used for Assumption 7; vertices come at solve
        B,
        D,
        polytope=s.faces(form),
        vertices=4 if valid else 1,
        form=form,
        lemma7_D=np.hstack([D, setting["hold_scale"] * B]) if valid else D,
        lemma9_bound=bool(setting["input_bound"]) and valid,
        options=OPTIONS,
    )


def tracking_data(s: TrackingSetting, setting: Mapping[str, Any], form: str) -> Theorem3Data:
    """The chain's data of the derived setting ``s`` and ``setting``, the case parameters."""
    b, model, w_max = s.bounds, s.model, s.model.w_max
    if form == "valid":
        verts, u_max, box = (
            model.vertex_systems(),
            s.limits,
            np.array([setting["e1_bar"], s.radius, s.radius]),
        )
    else:
        verts = [np.array(ch8.A0) + setting["shift"] * np.eye(3)]
        u_max = np.array([b["omega_max"] + setting["omega_max"], b["v_max"] + setting["v_max"]])
        box = np.array([setting["e1_bar"], s.xy, s.xy])
    return Theorem3Data(
        name="umr-et",
        form=form,
        vertices=verts,
        model=model,
        around=partial(_around, s, setting),
        box=box,
        x0=s.e0,
        u_max=u_max,
        limits=s.limits,
        w_max=w_max,
        lemma7_w_max=np.sqrt(2.0) * w_max if form == "valid" else w_max,  # ‖(w, δ/s)‖ ≤ √2 w_max
        params={k: setting[k] for k in PARAMS},
        certify=partial(certificate, s, setting, u_max),
        replaces=("hold_unsaturated",),  # one of the two ways "saturated_hold_covered" accepts
    )


def _around(s: TrackingSetting, setting, X2) -> TrackingModel:
    """The LPV description on |e1| ≤ max |e1| over ℰ(P) (at most ē1), where Lemma 9's law is used."""
    e1_p = min(setting["e1_bar"], float(np.sqrt(X2[0, 0])) * (1 + 1e-6))
    b = s.bounds
    return tracking_model(
        (b["v_min"], b["v_max"]), e1_p, setting["omega_max"], v_max=setting["v_max"], d_max=setting["d_max"]
    )
