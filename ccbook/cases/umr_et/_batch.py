"""The falsification hook of case ``umr-et``: the certified loop on the errors (119) as a BatchModel.

The certificate lives in error coordinates: ℰ(R) of e = (e1, e2, e3), the workspace polygon in
(e2, e3), the τ limits and h_min. The runs integrate the error dynamics (99) of
:class:`ccbook.sim.plants._unicycle.TrackingErrorPlant` (the wheel commands ω = ω_d − τ1,
v = v_d cos e1 − τ2 clipped at (ω_max, v_max), the slips d = w with |d_i| ≤ d_max) under the case's
switched law (120) on τ, the kernels of :mod:`ccbook.methods.sampled._trigger` (the inner law of the
case's ``switched`` controller). The reference has constant speeds per run: the uncertain parameters
θ = (v_d, ω_d) take the corners of [v̲_d, v̄_d] × [−ω̄_d, ω̄_d] (circular arcs are references of (98)
within the bounds the vertices cover), one plant each. Runs start on the boundary of the threshold set
ℰ(R) − ℰ(R_s) (the inner parallel surface at ε). The monitor is the ellipsoid monitor of ℰ(R) with the
faces, |τ_i| ≤ τ_i,max and the greedy slips sign(eᵀR D), D = B diag(ω_max, v_max), as before.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi._record import Design
from ccbook.loops._model import BatchModel
from ccbook.loops._monitors import ellipsoid_monitor
from ccbook.methods.sampled._tracking import B
from ccbook.sim.plants._unicycle import TrackingErrorPlant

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
    wheels = (setting["v_max"], setting["omega_max"])
    radius = sc["varepsilon"] if design.form == "valid" else sc["varepsilon"] ** 0.5
    thetas = tuple(
        (v, w) for v in (sc["v_d_min"], sc["v_d_max"]) for w in (-sc["omega_d_bar"], sc["omega_d_bar"])
    )
    faces = case.error_polytope(setting, design.form).b
    D = B @ np.diag([setting["omega_max"], setting["v_max"]])
    return BatchModel(
        name=case.name,
        x0=np.asarray(case.initial_error(setting), float),
        starts=lambda rng, count: threshold_surface(m["R"], radius, rng, count),
        b=faces,
        plants=tuple(TrackingErrorPlant(v, w, u_max=wheels) for v, w in thetas),
        thetas=thetas,
        law=lambda step: case._controller(design, setting, "switched").inner,  # holds by time, not by step
        monitor=ellipsoid_monitor(m["R"], faces, lim, D),
        w_bound=np.full(2, float(setting["d_max"])),
        dt=setting["dt"],
        t_final=setting["t_final"],
        h_min=setting["h_min"],
        setting=dict(setting),
    )
