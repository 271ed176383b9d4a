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

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.limits import check_steps
from ccbook.sim.unicycle import wrap_angle
from ccbook.validation import as_matrix, as_nonnegative, as_positive, as_vector

__all__ = ["UnitVectorGain", "TrackingIsm", "MODES"]

MODES = ("ism-continuous", "ism", "linear")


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
        """ζ(e) for e of shape (3,) or (N, 3)."""
        return self.kappa + self.f_max + self.a_max * np.linalg.norm(np.asarray(e, float), axis=-1)

    def peak(self, R) -> float:
        """Max ζ over ℰ(R) = κ + F_max + A_max λ_min(R)^(−½) (exact)."""
        return float(
            self.kappa + self.f_max + self.a_max * np.linalg.eigvalsh(np.asarray(R, float))[0] ** -0.5
        )


class TrackingIsm:
    """The unicycle tracking law (106): τ = σ(Ke) + u_I, sent as (v, ω) through (100).

    Parameters
    ----------
    reference : ccbook.sim.unicycle.Reference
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
    The controller protocol of :mod:`ccbook.sim.controllers` on the pose (x, y, θ); signals ``e1``,
    ``e2``, ``e3``, ``s1``, ``s2``, ``u0_1``, ``u0_2``, ``uI_1``, ``uI_2`` are recorded. Plain floats:
    this is the reference implementation, which the generic engine runs; :meth:`simulate` is the
    compiled fast path of the same closed loop (:mod:`ccbook.methods.ism.unit_vector_loop`).
    """

    def __init__(self, reference, K, A0, *, u0max, gain: UnitVectorGain, dt, mode="ism-continuous", eps=0.01):
        if mode not in MODES:
            raise InvalidInput("mode", mode, "must be one of " + ", ".join(MODES))
        self.reference = reference
        self._K = tuple(tuple(float(v) for v in row) for row in as_matrix("K", K, (2, 3)))
        A0 = as_matrix("A0", A0, (3, 3))
        self._GA0 = tuple(tuple(float(v) for v in row) for row in A0[:2])  # G A0 with G = Bᵀ
        lim = as_vector("u0max", np.broadcast_to(np.asarray(u0max, float), (2,)), 2)
        if np.any(lim <= 0):
            raise InvalidInput("u0max", u0max, "must be positive")
        self._u0max = (float(lim[0]), float(lim[1]))
        self.gain, self.mode = gain, mode
        self.dt, self.eps = as_positive("dt", dt), as_positive("eps", eps)
        self.reset()

    def reset(self) -> None:
        """Forget e(0) and the integral of (107)."""
        self._e0 = None
        self._int = [0.0, 0.0]
        self.signals = {}

    def __call__(self, t: float, x: tuple) -> tuple:
        """The wheel command (v, ω) at pose x."""
        xd, yd, thd, vd, wd = self.reference(t)
        px, py, th = x
        c, s_ = math.cos(th), math.sin(th)
        dx, dy = xd - px, yd - py
        e1 = wrap_angle(thd - th)
        e = (e1, c * dx + s_ * dy, c * dy - s_ * dx)
        (k1, k2) = self._K
        a1 = k1[0] * e[0] + k1[1] * e[1] + k1[2] * e[2]
        a2 = k2[0] * e[0] + k2[1] * e[1] + k2[2] * e[2]
        if self.mode == "linear":
            tau, u0, ui, sv = (a1, a2), (a1, a2), (0.0, 0.0), (0.0, 0.0)
        else:
            m1, m2 = self._u0max
            u0 = (m1 if a1 > m1 else (-m1 if a1 < -m1 else a1), m2 if a2 > m2 else (-m2 if a2 < -m2 else a2))
            if self._e0 is None:
                self._e0 = e
            e0 = self._e0
            g1, g2 = self._GA0
            sv = (e[0] - e0[0] - self._int[0], e[1] - e0[1] - self._int[1])
            self._int[0] += self.dt * (g1[0] * e[0] + g1[1] * e[1] + g1[2] * e[2] + u0[0])
            self._int[1] += self.dt * (g2[0] * e[0] + g2[1] * e[1] + g2[2] * e[2] + u0[1])
            g = self.gain
            zeta = g.kappa + g.f_max + g.a_max * math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            norm = math.sqrt(sv[0] * sv[0] + sv[1] * sv[1])
            if self.mode == "ism":
                scale = -zeta / norm if norm > 0.0 else 0.0
            else:
                scale = -zeta / (norm + self.eps)
            ui = (scale * sv[0], scale * sv[1])
            tau = (u0[0] + ui[0], u0[1] + ui[1])
        self.signals = {
            "e1": e[0],
            "e2": e[1],
            "e3": e[2],
            "s1": sv[0],
            "s2": sv[1],
            "u0_1": u0[0],
            "u0_2": u0[1],
            "uI_1": ui[0],
            "uI_2": ui[1],
        }
        return (vd * math.cos(e1) - tau[1], wd - tau[0])

    def simulate(self, plant, x0, *, t_final: float, dt: float, disturbance):
        """The closed loop with a unicycle, compiled: what ``engine.simulate(plant, self, ...)`` returns.

        Parameters
        ----------
        plant : ccbook.sim.unicycle.Unicycle
        x0 : array_like, shape (3,)
            Initial pose (x, y, θ).
        t_final, dt : float
            Explicit Euler with ``round(t_final / dt)`` steps.
        disturbance : disturbance with ``samples(t) -> ndarray (N, 2)``
            Slips (d1, d2) that depend on time only.

        Returns
        -------
        ccbook.sim.engine.Trajectory
            With the signals of this law and ``updates`` at every step.

        Raises
        ------
        InvalidInput
            Too many steps (:func:`ccbook.limits.check_steps`), before any work.
        """
        from ccbook.methods.ism.unit_vector_loop import MODE_CODES, SIGNALS, ism_loop
        from ccbook.sim.kernel_trajectory import kernel_trajectory
        from ccbook.sim.unicycle_kernel import curve_table

        pose = as_vector("x0", x0, 3)
        dt, t_final = as_positive("dt", dt), as_positive("t_final", t_final)
        check_steps(t_final, dt)
        steps = int(round(t_final / dt))
        W = np.ascontiguousarray(disturbance.samples(np.arange(steps + 1) * dt), dtype=float).reshape(
            steps + 1, 2
        )
        X, U, S = np.empty((steps + 1, 3)), np.empty((steps + 1, 2)), np.empty((steps + 1, len(SIGNALS)))
        g = self.gain
        count, diverged = ism_loop(
            pose, curve_table(self.reference, steps, dt), W, np.array(self._K), np.array(self._GA0),
            np.array(self._u0max), np.array([g.kappa, g.f_max, g.a_max]), MODE_CODES[self.mode],
            self.eps, self.dt, np.array(plant.u_max or (-1.0, -1.0)), dt, X, U, S,
        )  # fmt: skip
        return kernel_trajectory(dt, count, X, U, W, S, SIGNALS, None, diverged)
