"""The falsification hook of case ``umr-et``: the certified loop on the errors (119) as a BatchModel.

The certificate lives in error coordinates: ℰ(R) of e = (e1, e2, e3), the workspace polygon in
(e2, e3), the τ limits and h_min. The runs integrate the error dynamics (99) with the wheel commands
ω = ω_d − τ1, v = v_d cos e1 − τ2 clipped at (ω_max, v_max), the slips d = W (‖d‖_∞ ≤ d_max), and a
reference of constant speeds per run: the uncertain parameters θ = (v_d, ω_d) take the corners of
[v̲_d, v̄_d] × [−ω̄_d, ω̄_d] (circular arcs are references of (98) within the bounds the vertices cover).
Runs start on the boundary of the threshold set ℰ(R) − ℰ(R_s) (the inner parallel surface at ε).
Needs :mod:`ccbook.studies.falsification` (branch ``cert``); imported only by ``UmrEt.falsify_model``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi.record import Design
from ccbook.methods.sampled.batch import BatchSwitched
from ccbook.methods.sampled.tracking import B
from ccbook.sim.batch import BatchModel

__all__ = ["umr_et_model", "threshold_surface"]


def threshold_surface(R, radius: float, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` points y − ε n(y) for y uniform on ∂ℰ(R) directions, n the unit normal: shape (count, n)."""
    R = np.asarray(R, dtype=float)
    w, U = np.linalg.eigh(R)
    root_inv = U @ np.diag(w**-0.5) @ U.T
    dirs = rng.normal(size=(count, R.shape[0]))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    edge = dirs @ root_inv
    normal = edge @ R
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return edge - radius * normal


def umr_et_model(case, setting: Mapping[str, Any], design: Design) -> BatchModel:
    """The hook of the falsification harness for ``umr-et`` (module notes)."""
    m, sc = design.matrices, design.scalars
    lim = np.array([sc["tau1_max"], sc["tau2_max"]])
    v_max, om_max = setting["v_max"], setting["omega_max"]
    radius = sc["varepsilon"] if design.form == "valid" else sc["varepsilon"] ** 0.5
    thetas = tuple(
        (v, w) for v in (sc["v_d_min"], sc["v_d_max"]) for w in (-sc["omega_d_bar"], sc["omega_d_bar"])
    )
    faces = case.error_polytope(setting, design.form).b

    def rhs(X, U, W, theta):
        e1, e2, e3 = X[:, 0], X[:, 1], X[:, 2]
        vd, omd = theta[:, 0], theta[:, 1]
        om = np.clip(omd - U[:, 0], -om_max, om_max)
        v = np.clip(vd * np.cos(e1) - U[:, 1], -v_max, v_max)
        tau1, tau2 = omd - om, vd * np.cos(e1) - v
        rot = (1.0 + W[:, 0]) * om
        return np.column_stack(
            [-om * W[:, 0] + tau1, rot * e3 - v * W[:, 1] + tau2, -rot * e2 + vd * np.sin(e1)]
        )

    def law(runs, step):  # the sampler holds by time, not by step
        h = {"h_min": setting["h_min"], "h_bar": sc["h_bar"]}
        return BatchSwitched(m["K"], m["K2"], lim, R=m["R"], B=B, rho=setting["rho"], P=m["P"], **h)

    return BatchModel(
        name=case.name, x0=np.asarray(case.initial_error(setting), float), R=m["R"],
        starts=lambda rng, count: threshold_surface(m["R"], radius, rng, count), b=faces, u_max=lim,
        D=B @ np.diag([om_max, v_max]), w_max=setting["d_max"], rhs=rhs, controller=law,
        thetas=thetas, dt=setting["dt"], t_final=setting["t_final"], h_min=setting["h_min"],
        setting=dict(setting),
    )  # fmt: skip
