"""Chapter 8: the unicycle tracking-error model (119) as a chapter-5 plant, with its sets and limits.

The chapter-5 machinery (Lemmas 7–9, rule (73)) needs, for the error dynamics (101)/(119),
ė = A(ρ1)e + B(τ + F(ρ2)d), the vertex systems of A(ρ1), the disturbance matrix D, the input limits
of τ and the state constraints as a polytope. They are derived here from the velocity, slip and
reference bounds, never typed in.

Notes
-----
**Vertices.** The LPV description (104) is :func:`ccbook.sim._unicycle_lpv.vertex_model` (shared
with chapter 7), with A0 = ρ11,min E1 at the lower end of the ρ11 range. On the safe set |e1| ≤ ē1 < π
(a face of ℰ(R), checked by Lemma 7's box), sinc e1 ∈ [sinc ē1, 1] > 0 and v_d ∈ [v̲_d, v̄_d], so
ρ11 ∈ [v̲_d sinc ē1, v̄_d]; with |ω| ≤ ω_max and |d1| ≤ d_max, ρ12 ∈ [−(1 + d_max)ω_max,
(1 + d_max)ω_max]. The four corners give the vertex systems; A0 is Metzler and makes (A0, B)
controllable (Assumption 7). Without a bound on e1 the sign of ρ11 is free (sinc reaches −0.217) and
the e1 → e3 coupling flips across the vertices: the bound ē1 is a hypothesis of the certificate, not
a modelling convenience.

**Slips.** B F(ρ2) d = B diag(ω_max, v_max) w with w = −(d1 ω/ω_max, d2 v/v_max): |w_i| ≤ d_max while
|ω| ≤ ω_max and |v| ≤ v_max, so D = B diag(ω_max, v_max) and ‖w‖ ≤ w_max = √2 d_max.

**Input limits.** The wheels see ω = ω_d − τ1 and v = v_d cos e1 − τ2, so |τ1| ≤ ω_max − ω̄_d and
|τ2| ≤ v_max − v̄_d keep |ω| ≤ ω_max and |v| ≤ v_max. The thesis's τ̄1 = ω̄_d + ω_max and
τ̄2 = v̄_d + v_max (103) are only necessary: a τ at those bounds asks the wheels for up to 2ω̄_d + ω_max.

**Workspace.** The robot is at p = p_d − Rot(θ)(e2, e3), so x ∈ 𝒳 and y ∈ 𝒴 hold whenever
‖(e2, e3)‖ ≤ r, with r the smallest distance from the reference to the workspace's sides. A regular
m-gon with inradius r cos(π/m) lies inside that disc; ℰ(R) inside the m-gon (faces of (70e)) keeps the
robot in the workspace. The thesis's |e2|, |e3| ≤ xy-bar (102) is only necessary.

**The saturated hold.** Lemma 8 analyses a held K e(t_k); a held σ(K e(t_k)) that saturates is not
covered by it (the thesis omits that case). During a forced hold (at most h_min), σ(K e(t_k)) =
σ(K e(t)) + δ with |δ_i| ≤ δ̄_i (:func:`hold_drift`), a matched bounded input: Lemma 7 solved with the
extra disturbance channel s·B (D7 = [D, sB], ‖(w, δ/s)‖ ≤ √2 w_max whenever ‖δ̄‖ ≤ s w_max) keeps ℰ(R)
invariant and ℰ(P) attractive under the held saturated law too; outside forced holds rule (73) with
ρ = 1 gives V̇(held) ≤ V̇(now).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ccbook._validation import as_positive
from ccbook.core._lpv import PolytopicModel
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.sim._unicycle import B
from ccbook.sim._unicycle_lpv import E1, E2, rho_ranges, vertex_model

__all__ = [
    "hold_drift",
    "vertex_decrease",
    "B",
    "E1",
    "E2",
    "TrackingModel",
    "tracking_model",
    "virtual_limits",
    "workspace_radius",
    "disc_faces",
]


@dataclass(frozen=True)
class TrackingModel(PolytopicModel):
    """The polytopic description (104) of (119) on {|e1| ≤ ē1} with its slip channel D and w_max.

    ``A0``, ``vertices`` (the A_j at the corners of (ρ11, ρ12), shape (4, 3, 3)), ``vertex_systems()``
    (A0 + A_j) and ``a_max()`` (chapter 5's max_j ‖A_j‖, the thesis's shift A0 + A_max I) are those of
    :class:`~ccbook.core._lpv.PolytopicModel`.

    Attributes
    ----------
    rho11, rho12 : (float, float)
        The scheduling ranges.
    D : ndarray (3, 2)
    w_max : float
    """

    rho11: tuple[float, float]
    rho12: tuple[float, float]
    D: np.ndarray
    w_max: float


def tracking_model(
    v_d_range, e1_bar: float, omega_max: float, *, v_max: float, d_max: float
) -> TrackingModel:
    """Build :class:`TrackingModel` from the reference speeds, ē1, the velocity limits and d_max.

    Parameters
    ----------
    v_d_range : (float, float)
        0 < v̲_d ≤ v̄_d.
    e1_bar : float
        Bound on |e1| on the safe set, 0 < ē1 < π.
    omega_max, v_max : float
        Wheel limits.
    d_max : float
        Slip bound, 0 < d_max < 1.

    Returns
    -------
    TrackingModel
        The vertices (104) of :func:`~ccbook.sim._unicycle_lpv.vertex_model` with A0 at the lower end of
        the ρ11 range, D = B diag(ω_max, v_max) and w_max = √2 d_max.

    Raises
    ------
    InvalidInput
        Naming the argument that is out of its range.

    Examples
    --------
    >>> m = tracking_model((0.1, 0.3), 1.0, 3.0, v_max=0.7, d_max=0.03)
    >>> m.vertex_systems().shape, round(m.w_max, 4)
    ((4, 3, 3), 0.0424)
    """
    e1_bar, v_max = as_positive("e1_bar", e1_bar), as_positive("v_max", v_max)
    omega_max, d_max = as_positive("omega_max", omega_max), as_positive("d_max", d_max)
    rho11, rho12 = rho_ranges(v_d_range, omega_max, d_max, e1_bar=e1_bar)
    lpv = vertex_model(rho11, rho12, a0="lower")
    D = B @ np.diag([omega_max, v_max])
    return TrackingModel(lpv.A0, lpv.vertices, lpv.terms, rho11, rho12, D, math.sqrt(2.0) * d_max)


def virtual_limits(v_max: float, omega_max: float, *, v_d_max: float, omega_d_max: float) -> np.ndarray:
    """|τ| limits (ω_max − ω̄_d, v_max − v̄_d) that keep the wheel commands within their limits.

    Raises
    ------
    InvalidInput
        When the reference alone needs more than the wheels give (v̄_d ≥ v_max or ω̄_d ≥ ω_max).
    """
    if v_d_max >= v_max:
        raise InvalidInput("v_max", v_max, f"must exceed the reference's top speed v̄_d = {v_d_max:.4g}")
    if omega_d_max >= omega_max:
        raise InvalidInput("omega_max", omega_max, f"must exceed the reference's ω̄_d = {omega_d_max:.4g}")
    return np.array([omega_max - omega_d_max, v_max - v_d_max])


def workspace_radius(x_ref, y_ref, *, x_range, y_range) -> float:
    """The smallest distance r from the reference's range to the sides of the workspace box.

    Raises
    ------
    InvalidInput
        When the reference leaves (or touches) the workspace.
    """
    r = min(x_ref[0] - x_range[0], x_range[1] - x_ref[1], y_ref[0] - y_range[0], y_range[1] - y_ref[1])
    if not r > 0.0:
        raise InvalidInput(
            "workspace",
            (tuple(x_range), tuple(y_range)),
            "must contain the reference path with room to spare",
        )
    return float(r)


def disc_faces(radius: float, sides: int = 8) -> Polytope:
    """The m-gon {|(e2, e3)·n_k| ≤ r cos(π/m)} inside the disc ‖(e2, e3)‖ ≤ r, as a polytope in e."""
    r = as_positive("radius", radius)
    if not 3 <= int(sides) <= 64:
        raise InvalidInput("sides", sides, "must be between 3 and 64")
    m = int(sides)
    ang = 2.0 * np.pi * np.arange(m) / m
    inner = r * math.cos(math.pi / m)
    b = np.column_stack([np.zeros(m), np.cos(ang), np.sin(ang)]) / inner
    return Polytope(b)


def vertex_decrease(R, K, vertex_systems) -> float:
    """max_j λ_max(R^{−1/2} He{R(A_j + BK)} R^{−1/2}): negative is necessary for the valid (70a).

    Restricted to φ = 0 and w = 0, the vertex form of (70a) reads He{R(A_j + BK)} + γRPR ≺ 0, so a gain
    from any form (the printed one included) that makes this positive has no valid certificate with that R.
    """
    R = np.asarray(R, dtype=float)
    K = np.asarray(K, dtype=float)
    w, U = np.linalg.eigh(0.5 * (R + R.T))
    if np.any(w <= 0):
        raise InvalidInput("R", R, "must be positive definite")
    root_inv = U @ np.diag(w**-0.5) @ U.T
    worst = -np.inf
    for A in np.asarray(vertex_systems, dtype=float):
        G = R @ (A + B @ K)
        worst = max(worst, float(np.linalg.eigvalsh(root_inv @ (G + G.T) @ root_inv)[-1]))
    return worst


def hold_drift(K, X1, vertex_systems, *, rates, h_min: float) -> np.ndarray:
    """δ_i ≥ |K_i(e(t) − e(t_k))| over a hold of at most h_min inside ℰ(R), shape (p,).

    Along ė = A(ρ)e + B(τ + F d) with the held |τ_k| plus the slip term |F d|_k at most ``rates``
    (p,), |K_i ė| ≤ max_j ‖X1^{1/2} A_jᵀ K_iᵀ‖ + Σ_k |(K B)_ik| rates_k (the first term is convex in A,
    so its maximum over the polytope is at a vertex, and max over ℰ(R) of |c e| is √(c X1 cᵀ)). Then
    |σ(K_i e(t_k)) − σ(K_i e(t))| ≤ δ_i = h_min · that rate, σ being 1-Lipschitz.
    """
    K = np.asarray(K, dtype=float)
    X1 = np.asarray(X1, dtype=float)
    drift = np.array(
        [
            max(np.sqrt(K[i] @ A @ X1 @ A.T @ K[i]) for A in np.asarray(vertex_systems, float))
            for i in range(K.shape[0])
        ]
    )
    return as_positive("h_min", h_min) * (drift + np.abs(K @ B) @ np.asarray(rates, dtype=float))
