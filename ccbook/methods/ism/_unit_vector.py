"""Chapter 7: the unit-vector integral sliding mode (107)-(110), Lemma 10 and its continuous form (116).

For p inputs the sign of chapter 3 becomes a unit vector: with G = Bᵀ (GB = I),

    s = G[e − e(0)] − G∫(A0 e + B u0),           (107)
    ṡ = u_I + F(ρ2)d + G Σ_j α_j A_j e,            (108)
    u_I = −ζ(e) s/‖s‖,  ζ(e) = κ + F_max + A_max‖e‖   (109)-(110)

so sᵀṡ ≤ −κ‖s‖ while ‖F d‖ ≤ F_max and ‖G Σ α_j A_j e‖ ≤ A_max‖e‖ (Lemma 10): s stays at 0 from
t = 0. Each component obeys |u_I,i| ≤ ζ(e), so the input budget of channel i needs
max ζ over the safe set ≤ u_I,i max; on ℰ(R) that maximum is κ + F_max + A_max λ_min(R)^(−½).
(116) replaces s/‖s‖ by s/(‖s‖ + ε), which keeps ‖s‖ in a boundary layer instead of at 0.

The tracking controller applies τ = σ(u0) + u_I (106) with u0 = Ke (113), σ at u0_max per channel,
and sends the wheel command v = v_d cos e1 − τ2, ω = ω_d − τ1 (100).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_matrix, as_nonnegative, as_positive, as_vector
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelLaw, kernel
from ccbook.sim._unicycle import CurveModel, pose_errors, reference_model, wheels

__all__ = ["UnitVectorGain", "TrackingIsm", "TrackingLaw", "tracking_step", "rows", "MODES", "SIGNALS"]

#: the law's modes, in the order of their code ``TrackingLaw.mode``
MODES = ("ism-continuous", "ism", "linear")
#: the signals the law records, in the order it writes them
SIGNALS = ("e1", "e2", "e3", "s1", "s2", "u0_1", "u0_2", "uI_1", "uI_2")


@dataclass(frozen=True)
class UnitVectorGain:
    """ζ(e) = κ + F_max + A_max‖e‖ of (110).

    Attributes
    ----------
    kappa : float
        Reaching margin κ > 0.
    f_max : float
        Bound of ‖F(ρ2)d‖.
    a_max : float
        Bound of ‖G Σ α_j A_j‖ (Lemma 10).

    Examples
    --------
    >>> gain = UnitVectorGain(kappa=0.05, f_max=0.09, a_max=3.09)
    >>> round(gain.peak([[1e4, 0, 0], [0, 1e4, 0], [0, 0, 1e4]]), 4)  # ‖e‖ ≤ 0.01 on ℰ(R)
    0.1709
    """

    kappa: float
    f_max: float
    a_max: float

    def __post_init__(self):
        as_positive("kappa", self.kappa)
        as_nonnegative("f_max", self.f_max)
        as_nonnegative("a_max", self.a_max)

    def zeta(self, e) -> np.ndarray | float:
        """ζ(e) for e of shape (3,) or (N, 3).

        Parameters
        ----------
        e : array_like, shape (3,) or (N, 3)

        Returns
        -------
        float or ndarray, shape (N,)
        """
        return self.kappa + self.f_max + self.a_max * np.linalg.norm(np.asarray(e, float), axis=-1)

    def peak(self, R) -> float:
        """Max ζ over ℰ(R) = κ + F_max + A_max λ_min(R)^(−½) (exact).

        Parameters
        ----------
        R : array_like, shape (3, 3)
            ℰ(R).

        Returns
        -------
        float
        """
        return float(
            self.kappa + self.f_max + self.a_max * np.linalg.eigvalsh(np.asarray(R, float))[0] ** -0.5
        )


@kernel
def tracking_reset(law, state):
    """A new run: e(0) not seen yet (state = seen, e(0) (3), the integral of (107) (2))."""
    for i in range(6):
        state[i] = 0.0


@kernel
def unit_vector_tau(law, state, e1, e2, e3, sig):
    """τ = σ(Ke) + u_I of (106), (109)/(116) at the errors e = (e1, e2, e3), the integral of (107) updated.

    The integral ∫(G A0 e + u0) is accumulated by explicit Euler with the law's ``dt``, once per call;
    ``sig`` receives the signals :data:`SIGNALS`.
    """
    K1, K2 = law.K
    a1 = K1[0] * e1 + K1[1] * e2 + K1[2] * e3
    a2 = K2[0] * e1 + K2[1] * e2 + K2[2] * e3
    sig[0], sig[1], sig[2] = e1, e2, e3
    if law.mode == 2:
        sig[3], sig[4], sig[5], sig[6], sig[7], sig[8] = 0.0, 0.0, a1, a2, 0.0, 0.0
        return a1, a2
    if state[0] == 0.0:
        state[0], state[1], state[2], state[3] = 1.0, e1, e2, e3
    m1, m2 = law.u0max
    u1 = m1 if a1 > m1 else (-m1 if a1 < -m1 else a1)
    u2 = m2 if a2 > m2 else (-m2 if a2 < -m2 else a2)
    s1 = e1 - state[1] - state[4]
    s2 = e2 - state[2] - state[5]
    G1, G2 = law.GA0
    state[4] += law.dt * (G1[0] * e1 + G1[1] * e2 + G1[2] * e3 + u1)
    state[5] += law.dt * (G2[0] * e1 + G2[1] * e2 + G2[2] * e3 + u2)
    zeta = law.kappa + law.f_max + law.a_max * math.sqrt(e1 * e1 + e2 * e2 + e3 * e3)
    norm = math.sqrt(s1 * s1 + s2 * s2)
    if law.mode == 1:
        scale = -zeta / norm if norm > 0.0 else 0.0
    else:
        scale = -zeta / (norm + law.eps)
    i1, i2 = scale * s1, scale * s2
    sig[3], sig[4], sig[5], sig[6], sig[7], sig[8] = s1, s2, u1, u2, i1, i2
    return u1 + i1, u2 + i2


@kernel
def tracking_step(law, state, t, x, u, sig):
    """The wheel command (v, ω) of (100) for τ of (106) at the pose x = (x, y, θ); always sends."""
    xd, yd, thd, vd, omd = reference_model(law.ref, t)
    e1, e2, e3 = pose_errors(x[0], x[1], x[2], xd, yd, thd)
    tau1, tau2 = unit_vector_tau(law, state, e1, e2, e3, sig)
    u[0], u[1] = wheels(e1, tau1, tau2, vd, omd)
    return True


class TrackingLaw(NamedTuple):
    """The numbers of :class:`TrackingIsm`.

    The reference's :class:`~ccbook.sim._unicycle.CurveModel`, K and G A0 (two rows of three floats,
    :func:`rows`), u0max (two floats), κ, F_max and A_max of (110), ε of (116), the step dt of the
    integral and the mode's index in :data:`MODES`. Only floats: a NamedTuple that holds arrays makes
    every compiled call that passes it count references to each of them, which here would cost more
    than the law's arithmetic.
    """

    ref: CurveModel
    K: tuple
    GA0: tuple
    u0max: tuple
    kappa: float
    f_max: float
    a_max: float
    eps: float
    dt: float
    mode: int
    reset = tracking_reset
    step = tracking_step


def rows(M) -> tuple:
    """A small matrix as a tuple of rows of floats (numbers in a kernel's NamedTuple, no arrays)."""
    return tuple(tuple(float(v) for v in row) for row in M)


class TrackingIsm(KernelLaw):
    """The unicycle tracking law (106): τ = σ(Ke) + u_I, sent as (v, ω) through (100).

    Parameters
    ----------
    reference : ccbook.sim._unicycle.Reference
    K : array_like, shape (2, 3)
    A0 : array_like, shape (3, 3)
        The nominal matrix of (104) used in the sliding variable (107).
    u0max : array_like, shape (2,)
        Levels of σ on u0.
    gain : UnitVectorGain
    dt : float
        The simulation step: the integral of (107) is accumulated by explicit Euler, once per call.
    mode : {"ism-continuous", "ism", "linear"}
        (116), (109), or u0 = Ke alone (unsaturated).
    eps : float
        ε of (116).

    Notes
    -----
    A law on the pose (x, y, θ): at each call the reference (98) at t, the errors (97), τ and the
    wheel command. Signals :data:`SIGNALS` are recorded. The law itself is :func:`tracking_step` (its
    numbers :class:`TrackingLaw`): :func:`ccbook.loops.simulate` runs it compiled, and this object
    calls it in plain Python.
    """

    p, state_size, signal_names = 2, 6, SIGNALS

    def __init__(self, reference, K, A0, *, u0max, gain: UnitVectorGain, dt, mode="ism-continuous", eps=0.01):
        if mode not in MODES:
            raise InvalidInput("mode", mode, "must be one of " + ", ".join(MODES))
        self.reference = reference
        K = as_matrix("K", K, (2, 3))
        A0 = as_matrix("A0", A0, (3, 3))
        lim = as_vector("u0max", np.broadcast_to(np.asarray(u0max, float), (2,)), 2)
        if np.any(lim <= 0):
            raise InvalidInput("u0max", u0max, "must be positive")
        self.gain, self.mode = gain, mode
        self.dt, self.eps = as_positive("dt", dt), as_positive("eps", eps)
        self.kernel = TrackingLaw(
            reference.kernel,
            rows(K),
            rows(A0[:2]),  # G A0 with G = Bᵀ
            (float(lim[0]), float(lim[1])),
            float(gain.kappa),
            float(gain.f_max),
            float(gain.a_max),
            self.eps,
            self.dt,
            MODES.index(mode),
        )
        self.reset()
