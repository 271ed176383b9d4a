"""Chapter 5's sampled laws: the event-trigger rule (73), the threshold set ℰ(R_s), and the switch (68).

Notes
-----
**Rule (73).** With W(t, u0) = S_e(t) xᵀRBσ(u0) and S_e = 1/(1 − xᵀRx), the held value σ(u0(t_k))
is replaced by σ(Kx(t)) when W(t, u0(t_k)) > ρ W(t, u0(t)) and at least h_min has passed since the
last update (Algorithm 5.1). The thesis calls (84) equivalent to V̇(x, u0(t_k)) ≤ ρ V̇(x, u0(t)), (83);
that holds only for ρ = 1, since V̇ = 2S_e xᵀR(f(x) + Dw) + 2W and the drift is not scaled by ρ.

**Threshold set, (74)–(76).** During a forced hold (the rule fires before h_min) the input stays at a
value in 𝒰. The thesis bounds ‖x(t)‖ on [t_k, t_k + h_min] by (74) with e^{(A0 + A_max I)s} and
λ_max(R)^{−1/2}, and sets R_s = ε⁻¹I. The workbook bounds the *displacement* e = x − x(t_k), which is
what keeps x in ℰ(R): ė = A(x)e + A(x)x(t_k) + Bu + Dw with A(x) a convex mix of the vertices, so
d‖e‖/dt ≤ μ̄‖e‖ + c with μ̄ = max_j μ₂(A0 + A_j) (the logarithmic norm is convex) and
c = max_j ‖(A0 + A_j)X1^{1/2}‖ + ‖B‖‖u_max‖ + ‖D‖w_max. Grönwall's inequality (Lemma 2) gives
‖e(t)‖ ≤ ε := c (e^{μ̄ h_min} − 1)/μ̄. ℰ(R_s) is the ball of radius ε (R_s = ε⁻²I) and ℰ(R) − ℰ(R_s)
is read as the Pontryagin difference {x : x + ℰ(R_s) ⊂ ℰ(R)}: a hold that starts there stays in ℰ(R).

**Kernels.** :class:`Rule73` is a trigger kernel (:func:`rule73_fires`, called by
:class:`ccbook.sim._controllers.EventTriggered` and by the switched law), :class:`SwitchedSampler` a
law made of two laws and a trigger (:func:`switched_step`): the same functions run the engine's
plain-Python steps and the compiled loops of :mod:`ccbook.loops`, for any state size n and input
size p (chapter 8 applies them to the unicycle's error state, n = 3, p = 2).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy.linalg import expm, sqrtm

from ccbook._validation import as_bound, as_matrix, as_positive
from ccbook.errors import InvalidInput
from ccbook.sim._controllers import Linear, SaturatedLinear, clip, quadratic, row_dot, send_or_hold
from ccbook.sim._kernels import KernelLaw, KernelTrigger, fires, kernel, python, reset, trigger_part

__all__ = [
    "Rule73",
    "Rule73Trigger",
    "rule73_fires",
    "rule73_w",
    "SwitchedSampler",
    "SwitchedLaw",
    "switched_step",
    "excursion_radius",
    "thesis_epsilon",
    "erosion_boundary",
    "threshold_level",
]

#: the largest exponent math.expm1 takes (e^709 is the largest float's order)
_EXP_MAX = 700.0


@kernel
def safe_gap(R, x):
    """1 − xᵀRx, the denominator of S_e; 10⁻³⁰⁰ where it vanishes (on ∂ℰ(R))."""
    gap = 1.0 - quadratic(R, x)
    return 1e-300 if gap == 0.0 else gap


@kernel
def rule73_w(trig, x, u):
    """W(t, u) = S_e xᵀRB σ(u) at the state x (x (n,), u (p,))."""
    BtR, lim, acc = trig.BtR, trig.u_max, 0.0
    for i in range(BtR.shape[0]):
        acc += row_dot(BtR, i, x) * clip(u[i], lim[i])
    return acc / safe_gap(trig.R, x)


@kernel
def rule73_fires(trig, t, x, held):
    """(73): W(t, u_held) > ρ W(t, σ(K x)), with u_held (p,) the value on the channel."""
    gap = safe_gap(trig.R, x)
    BtR, K, lim = trig.BtR, trig.K, trig.u_max
    w_held, w_now = 0.0, 0.0
    for i in range(BtR.shape[0]):
        s = row_dot(BtR, i, x)
        w_held += s * clip(held[i], lim[i])
        w_now += s * clip(row_dot(K, i, x), lim[i])
    return w_held / gap > trig.rho * (w_now / gap)


class Rule73Trigger(NamedTuple):
    """The numbers of :class:`Rule73`: R (n, n), BᵀR (p, n), K (p, n), u_max (p,), ρ."""

    R: np.ndarray
    BtR: np.ndarray
    K: np.ndarray
    u_max: np.ndarray
    rho: float
    fires = rule73_fires


class Rule73(KernelTrigger):
    """The trigger of (73): True when W(t, u0(t_k)) > ρ W(t, u0(t)) (the kernel :func:`rule73_fires`).

    Parameters
    ----------
    R : array_like, shape (n, n)
    B : array_like, shape (n, p)
    K : array_like, shape (p, n)
    u_max : array_like, shape (p,)
    rho : float
        ρ > 0.
    """

    def __init__(self, R, B, K, *, u_max, rho: float):
        R = as_matrix("R", R)
        n = R.shape[0]
        B = as_matrix("B", B, (n, None))
        K = as_matrix("K", K, (B.shape[1], n))
        self.rho = as_positive("rho", rho)
        self.u_max = tuple(float(v) for v in as_bound("u_max", u_max, B.shape[1]))
        self.kernel = Rule73Trigger(
            np.ascontiguousarray(R),
            np.ascontiguousarray(B.T @ R),
            np.ascontiguousarray(K),
            np.array(self.u_max),
            self.rho,
        )

    def w(self, x: tuple, u: tuple) -> float:
        """W(t, u) = S_e xᵀRB σ(u) at the state x, with S_e = 1/(1 − xᵀRx) (1/10⁻³⁰⁰ on ∂ℰ(R)).

        Parameters
        ----------
        x : sequence of float, shape (n,)
            The state.
        u : sequence of float, shape (p,)
            The input before saturation.

        Returns
        -------
        float
        """
        return float(python(rule73_w)(self.kernel, np.asarray(x, dtype=float), np.asarray(u, dtype=float)))


@kernel
def switched_reset(law, state):
    """Nothing held: state = (last update, −∞; its mode, −1; held u (p); outside, inside laws' states)."""
    state[0] = -np.inf
    state[1] = -1.0
    own = 2 + law.p
    reset(law.outside, state[own : own + law.outside_size])
    reset(law.inside, state[own + law.outside_size :])


@kernel
def switched_step(law, state, t, x, u, sig):
    """(68): outside ℰ(P) the outside law when the trigger fires, inside it the inside law every h̄.

    No update before h_min has passed since the last one (of either law); a change of mode, or
    nothing held, sends at the first instant h_min allows. ``sig[0]`` is the mode of the last update.
    """
    own, size = 2 + law.p, law.outside_size
    since = t - state[0]
    sent = inside = False
    if since >= law.h_min * (1.0 - 1e-9):
        inside = quadratic(law.P, x) <= 1.0
        mode = 1.0 if inside else 0.0
        if mode != state[1]:
            sent = True
        elif inside:
            sent = since >= law.h_bar * (1.0 - 1e-9)
        else:
            sent = fires(law.trigger, t, x, state[2:own])
        if sent:
            state[0], state[1] = t, mode
    sig[0] = state[1]
    held = state[2:own]
    if sent and inside:
        return send_or_hold(True, law.inside, state[own + size :], law.inside_signals, held, t, x, u)
    return send_or_hold(sent, law.outside, state[own : own + size], law.outside_signals, held, t, x, u)


class SwitchedLaw(NamedTuple):
    """The numbers of :class:`SwitchedSampler`: the two laws, the trigger, ℰ(P), h_min, h̄ and sizes."""

    outside: tuple
    inside: tuple
    trigger: tuple
    P: np.ndarray
    h_min: float
    h_bar: float
    p: int
    outside_size: int
    outside_signals: int
    inside_signals: int
    reset = switched_reset
    step = switched_step


class SwitchedSampler(KernelLaw):
    """The switched law (68): (73) outside ℰ(P), û = K2 x(t_k) every h̄ inside (:func:`switched_step`).

    Parameters
    ----------
    K : array_like, shape (p, n)
        Lemma 7's gain; outside ℰ(P) the law sends σ(K x) when ``trigger`` fires.
    u_max : array_like, shape (p,)
    trigger : Rule73 or callable
        ``trigger(t, x, u_held) -> bool``; a callable other than a
        :class:`~ccbook.sim._kernels.KernelTrigger` runs in plain Python.
    K2 : array_like, shape (p, n)
        Lemma 9's gain, sent unsaturated inside ℰ(P) every ``h_bar``.
    P : array_like, shape (n, n)
        The switching set ℰ(P).
    h_min, h_bar : float
        The minimum inter-update time (always enforced, whichever law sends) and the period.

    Notes
    -----
    Both laws share the channel, so h_min counts from the last update of either. When the mode
    changes, the held value belongs to the other law: the new law sends at the first instant h_min
    allows. ``signals`` exposes ``mode`` (1 inside ℰ(P)) of the last update.
    """

    signal_names = ("mode",)

    def __init__(self, K, u_max, trigger, *, K2, P, h_min: float, h_bar: float):
        outside = SaturatedLinear(K, u_max)
        p, n = outside.K.shape
        inside = Linear(as_matrix("K2", K2, (p, n)))
        P = as_matrix("P", P, (n, n))
        self.h_min, self.h_bar = as_positive("h_min", h_min), as_positive("h_bar", h_bar)
        if self.h_bar < self.h_min:
            raise InvalidInput("h_bar", h_bar, f"must be at least h_min = {h_min:g}")
        self.trigger, self.p = trigger, p
        self.compiled = isinstance(trigger, KernelTrigger)
        self.state_size = 2 + p
        self.kernel = SwitchedLaw(
            outside.kernel,
            inside.kernel,
            trigger_part(trigger),
            np.ascontiguousarray(P),
            self.h_min,
            self.h_bar,
            p,
            0,
            0,
            0,
        )
        self.reset()


def _log_norm(A: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(0.5 * (A + A.T))[-1])


def excursion_radius(vertex_systems, X1, B, *, D, u_max, w_max: float, h_min: float) -> float:
    """ε: the largest ‖x(t) − x(t_k)‖ over a hold of h_min from ℰ(R) (module notes), by Grönwall.

    Parameters
    ----------
    vertex_systems : array_like, shape (N, n, n)
        A0 + A_j, on a box that contains ℰ(R).
    X1 : array_like, shape (n, n)
        R⁻¹.
    B, D : arrays (n, p), (n, q)
    u_max : array_like (p,)
    w_max, h_min : float

    Returns
    -------
    float
        ε, the radius of the ball around x(t_k) that holds x(t) for t ∈ [t_k, t_k + h_min].
    """
    mats = np.asarray(vertex_systems, dtype=float)
    root = np.real(sqrtm(as_matrix("X1", X1)))
    mu = max(_log_norm(A) for A in mats)
    lim = as_bound("u_max", u_max, np.shape(B)[1])
    c = max(np.linalg.norm(A @ root, 2) for A in mats)
    c += np.linalg.norm(B, 2) * np.linalg.norm(lim) + np.linalg.norm(D, 2) * as_positive("w_max", w_max)
    h = as_positive("h_min", h_min)
    if mu * h > _EXP_MAX:
        raise InvalidInput(
            "h_min",
            h_min,
            f"the hold's excursion grows as e^(μ h_min) with μ = {mu:.3g}: h_min ≤ {_EXP_MAX / mu:.3g}",
        )
    growth = h if abs(mu) < 1e-12 else math.expm1(mu * h) / mu
    return float(c * growth)


def thesis_epsilon(A0, a_max: float, K, *, R, D, w_max: float, h_min: float, num: int = 201) -> dict:
    """(74)–(76) as printed: ε = ‖e^{A_ψ h_min}‖ λ_max(R)^{−1/2} + h_min ε1 ε2, A_ψ = A0 + A_max I.

    Parameters
    ----------
    A0 : array_like, shape (n, n)
    a_max : float
        A_max of chapter 5 (:meth:`PolytopicModel.a_max`).
    K : array_like, shape (p, n)
    R : array_like, shape (n, n)
        The gain and the ellipsoid ℰ(R) of the design.
    D : array_like, shape (n, q)
    w_max : float
        The disturbance bound.
    h_min : float
        The smallest inter-event time [s].
    num : int
        The grid of s ∈ [0, h_min] over which ε2 = max ‖e^{A_ψ (h_min − s)}‖ is taken.

    Returns
    -------
    dict
        ``epsilon``, ``epsilon1`` and ``epsilon2`` of (74)–(76).
    """
    A = np.asarray(A0, dtype=float) + a_max * np.eye(np.shape(A0)[0])
    lam = float(np.linalg.eigvalsh(np.asarray(R, dtype=float))[-1])
    eps1 = np.linalg.norm(K, 2) * lam**-0.5 + math.sqrt(2) * np.linalg.norm(D, 2) * w_max
    eps2 = max(np.linalg.norm(expm(A * (h_min - s)), 2) for s in np.linspace(0.0, h_min, num))
    eps = np.linalg.norm(expm(A * h_min), 2) * lam**-0.5 + h_min * eps1 * eps2
    return {"epsilon": float(eps), "epsilon1": float(eps1), "epsilon2": float(eps2)}


def erosion_boundary(R, radius: float, num: int = 400) -> np.ndarray:
    """Boundary points of the Pontryagin difference ℰ(R) ⊖ {‖e‖ ≤ radius} in the plane, shape (m, 2).

    The inner parallel curve x(θ) − radius·n(θ) of the ellipse, keeping the points that lie in the
    difference (support-function test over ``num`` directions); empty when the difference is empty.
    """
    R = as_matrix("R", R, (2, 2))
    X1 = np.linalg.inv(R)
    ang = np.linspace(0.0, 2 * np.pi, num, endpoint=False)
    dirs = np.column_stack([np.cos(ang), np.sin(ang)])
    support = np.sqrt(np.einsum("ij,jk,ik->i", dirs, X1, dirs))
    edge = (dirs @ X1) / support[:, None]
    pts = edge - radius * dirs
    slack = support[None, :] - radius - pts @ dirs.T
    keep = np.all(slack >= -1e-9 * (1 + support.max()), axis=1)
    return pts[keep]


def threshold_level(R, radius: float, x) -> float:
    """Max of yᵀRy over the ball ‖y − x‖ ≤ radius (exact): ≤ 1 exactly when x ∈ ℰ(R) − ℰ(R_s).

    Parameters
    ----------
    R : array_like, shape (n, n)
        ℰ(R) = {y : yᵀRy ≤ 1}.
    radius : float
        The ball's radius, positive.
    x : array_like, shape (n,)
        The ball's centre.

    Returns
    -------
    float
        max yᵀRy over the ball.
    """
    from ccbook.core.sets import Ellipsoid

    R = as_matrix("R", R)
    ball = Ellipsoid(np.eye(R.shape[0]) / as_positive("radius", radius) ** 2, x)
    return Ellipsoid(R).max_level_on(ball)
