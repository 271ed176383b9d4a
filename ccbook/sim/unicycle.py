"""The unicycle mobile robot of chapters 7 and 8: kinematics, reference model, errors, error dynamics.

Conventions (shared by chapters 7 and 8)
----------------------------------------
- Pose (plant state) ``(x, y, θ)`` [m, m, rad]; input ``u = (v, ω)`` [m/s, rad/s]; disturbance
  ``w = (d1, d2)``, the multiplicative slips of (96) (d1 on ω, d2 on v).
- Tracking errors ``e = (e1, e2, e3)`` of (97); e1 is an angle and is returned in (−π, π] (the
  kinematics see e1 only through cos e1 and sin e1, so (99) is unchanged off the wrap).
- Virtual inputs ``τ = (τ1, τ2)`` of (100): τ1 acts on the heading, τ2 on the speed.

Notes
-----
Kinematics (96): θ̇ = (1 + d1)ω, ẋ = (1 + d2)v cos θ, ẏ = (1 + d2)v sin θ, with −1 < d_i ≤ d_max < 1.
Reference model (98): θ̇_d = ω_d, ẋ_d = v_d cos θ_d, ẏ_d = v_d sin θ_d. For a curve (x_d(t), y_d(t)),
v_d = √(ẋ_d² + ẏ_d²), ω_d = (ẋ_dÿ_d − ẏ_dẍ_d)/v_d², and θ_d = θ_d(0) + ∫ω_d with
θ_d(0) = atan2(ẏ_d(0), ẋ_d(0)); while v_d > 0 this is the continuous heading atan2(ẏ_d, ẋ_d). The
thesis prints θ_d = ∫₀ᵗω_d (θ_d(0) = 0), which does not reproduce its curves (the lemniscate starts
along +y: θ_d(0) = π/2, chapter 8's printed e1(0) = 1.5708).
Error dynamics (99)-(100): ė1 = −ωd1 + τ1, ė2 = (1 + d1)ωe3 − vd2 + τ2, ė3 = −(1 + d1)ωe2 + v_d sin e1,
τ1 = ω_d − ω, τ2 = v_d cos e1 − v. LPV form (101): ė = A(ρ1)e + B(τ + F(ρ2)d) with
A(ρ1) = [[0, 0, 0], [0, 0, ρ12], [ρ11, −ρ12, 0]], ρ11 = v_d sinc e1, ρ12 = (1 + d1)ω,
B = [[1, 0], [0, 1], [0, 0]], F(ρ2) = diag(−ω, −v).

The plain-float code here is the reference implementation (the generic engine runs it); the same
equations, compiled with numba for the cases' own closed loops, are :mod:`ccbook.sim.unicycle_kernel`.
"""

from __future__ import annotations

import math

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.validation import as_positive, as_vector

__all__ = [
    "B",
    "Unicycle",
    "Reference",
    "Lemniscate",
    "Sine",
    "wrap_angle",
    "sinc",
    "tracking_errors",
    "error_rates",
    "virtual_inputs",
    "inputs_from_virtual",
    "error_matrix",
    "slip_matrix",
]

B = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
_TWO_PI = 2.0 * math.pi
_BOUNDS_KEPT = 8  # horizons whose bounds a reference keeps (Reference.bounds)


def wrap_angle(a):
    """An angle (float or array) wrapped to (−π, π]."""
    if isinstance(a, float | int):
        r = math.fmod(a + math.pi, _TWO_PI)
        return (r + _TWO_PI if r <= 0.0 else r) - math.pi
    a = np.asarray(a, dtype=float)
    r = np.mod(a + np.pi, _TWO_PI)
    return np.where(r == 0.0, _TWO_PI, r) - np.pi


def sinc(e1):
    """sin(e1)/e1 with sinc(0) = 1 (unnormalised; float or array)."""
    if isinstance(e1, float | int):
        return 1.0 if e1 == 0.0 else math.sin(e1) / e1
    return np.sinc(np.asarray(e1, dtype=float) / np.pi)


class Unicycle:
    """The perturbed unicycle kinematics (96) as an engine plant: pose (x, y, θ), u = (v, ω), w = (d1, d2).

    Parameters
    ----------
    u_max : (float, float), optional
        Wheel limits (v_max, ω_max) applied inside the plant (the robot's actuators saturate);
        ``None`` applies u as given.

    Examples
    --------
    >>> Unicycle()(0.0, (0.0, 0.0, 0.0), (1.0, 0.5), (0.0, 0.1))
    (1.1, 0.0, 0.5)
    """

    n, p, q = 3, 2, 2

    def __init__(self, u_max=None):
        if u_max is None:
            self.u_max = None
        else:
            lim = as_vector("u_max", u_max, 2)
            if np.any(lim <= 0):
                raise InvalidInput("u_max", u_max, "must be positive (v_max, ω_max)")
            self.u_max = (float(lim[0]), float(lim[1]))

    def __call__(self, t: float, x: tuple, u: tuple, w: tuple) -> tuple:
        """The right-hand side (96) at pose x = (x, y, θ)."""
        v, om = u
        if self.u_max is not None:
            vm, wm = self.u_max
            v = vm if v > vm else (-vm if v < -vm else v)
            om = wm if om > wm else (-wm if om < -wm else om)
        sp = (1.0 + w[1]) * v
        th = x[2]
        return (sp * math.cos(th), sp * math.sin(th), (1.0 + w[0]) * om)


class Reference:
    """A reference curve (x_d(t), y_d(t)) and its reference model (98).

    Subclasses define ``_curve(t, lib)`` returning (x, ẋ, ẍ, y, ẏ, ÿ) with ``lib`` = ``math``
    (floats) or ``numpy`` (arrays), and ``period`` (seconds after which v_d, ω_d repeat).
    """

    name = "reference"
    period = 1.0

    def __call__(self, t: float) -> tuple[float, float, float, float, float]:
        """(x_d, y_d, θ_d, v_d, ω_d) at time t in plain floats; θ_d in (−π, π]."""
        x, dx, ddx, y, dy, ddy = self._curve(t, math)
        v2 = dx * dx + dy * dy
        return (x, y, math.atan2(dy, dx), math.sqrt(v2), (dx * ddy - dy * ddx) / v2)

    def curve(self, t) -> tuple:
        """(x, ẋ, ẍ, y, ẏ, ÿ) on a time grid t of shape (N,): six arrays of shape (N,)."""
        t = np.asarray(t, dtype=float)
        return tuple(np.broadcast_to(v, t.shape) for v in self._curve(t, np))

    def sample(self, t, *, heading: bool = True) -> dict:
        """The reference on a time grid: arrays ``x, y, theta`` (continuous, unwrapped), ``v``, ``omega``.

        ``heading=False`` leaves ``theta`` out (unwrapping is the costly part).
        """
        t = np.asarray(t, dtype=float)
        x, dx, ddx, y, dy, ddy = self._curve(t, np)
        v2 = dx * dx + dy * dy
        out = {"x": x, "y": y, "v": np.sqrt(v2), "omega": (dx * ddy - dy * ddx) / v2}
        if heading:
            out["theta"] = np.unwrap(np.arctan2(dy, dx)) if t.ndim else np.arctan2(dy, dx)
        return out

    def pose(self, t) -> np.ndarray:
        """Reference poses (x_d, y_d, θ_d), shape (N, 3) for t of shape (N,)."""
        s = self.sample(t)
        return np.stack([s["x"], s["y"], s["theta"]], axis=-1)

    def bounds(self, t_final: float | None = None, points: int = 20001) -> dict:
        """Ranges over one period (speeds) and over [0, t_final] (positions), on a grid.

        Returns ``v_min``, ``v_max`` (v̲_d, v̄_d of (98)), ``omega_max`` (ω̄_d), ``x``, ``y``
        (min, max pairs). A fine grid of a smooth curve: the error is O(period²/points²). The result
        is kept on the instance for the last few horizons (a reference does not change).
        """
        if not 10 <= int(points) <= 10**6:
            raise InvalidInput("points", points, "must be between 10 and 1e6")
        t_end = self.period if t_final is None else as_positive("t_final", t_final)
        kept = self.__dict__.setdefault("_bounds", {})  # a umr design asks twice per slider move, ~3 ms each
        key = (t_end, int(points))
        if key not in kept:
            if len(kept) >= _BOUNDS_KEPT:
                kept.pop(next(iter(kept)))
            s = self.sample(np.linspace(0.0, self.period, int(points)), heading=False)
            p = self.sample(np.linspace(0.0, t_end, int(points)), heading=False)
            kept[key] = {
                "v_min": float(s["v"].min()),
                "v_max": float(s["v"].max()),
                "omega_max": float(np.abs(s["omega"]).max()),
                "x": (float(p["x"].min()), float(p["x"].max())),
                "y": (float(p["y"].min()), float(p["y"].max())),
            }
        return dict(kept[key])


class Lemniscate(Reference):
    """x_d = a cos(ω0 t), y_d = b sin(2ω0 t) (section 7.5.1: a = b = 1, ω0 = 0.15).

    Examples
    --------
    >>> x_d, y_d, theta_d, v_d, omega_d = Lemniscate()(0.0)
    >>> round(theta_d, 4), round(v_d, 2)  # it starts along +y: θ_d(0) = π/2, not the printed 0
    (1.5708, 0.3)
    """

    name = "lemniscate"

    def __init__(self, omega0: float = 0.15, a: float = 1.0, b: float = 1.0):
        self.omega0 = as_positive("omega0", omega0)
        self.a, self.b = as_positive("a", a), as_positive("b", b)
        self.period = _TWO_PI / self.omega0

    def _curve(self, t, lib):
        w, a, b = self.omega0, self.a, self.b
        c1, s1 = lib.cos(w * t), lib.sin(w * t)
        c2, s2 = lib.cos(2.0 * w * t), lib.sin(2.0 * w * t)
        return (a * c1, -a * w * s1, -a * w * w * c1, b * s2, 2.0 * b * w * c2, -4.0 * b * w * w * s2)


class Sine(Reference):
    """x_d = x_start + ω0 t, y_d = b sin(2ω0 t) (section 7.5.2: x_start = 0, b = 1, ω0 = 0.15)."""

    name = "sine"

    def __init__(self, omega0: float = 0.15, b: float = 1.0, x_start: float = 0.0):
        self.omega0 = as_positive("omega0", omega0)
        self.b = as_positive("b", b)
        self.x_start = float(as_vector("x_start", x_start, 1)[0])
        self.period = math.pi / self.omega0

    def _curve(self, t, lib):
        w, b = self.omega0, self.b
        c2, s2 = lib.cos(2.0 * w * t), lib.sin(2.0 * w * t)
        one = t * 0.0 + 1.0
        return (self.x_start + w * t, w * one, 0.0 * one, b * s2, 2.0 * b * w * c2, -4.0 * b * w * w * s2)


def tracking_errors(pose, ref_pose) -> np.ndarray:
    """The errors (97) e = (e1, e2, e3), shape (..., 3), from poses (x, y, θ) of shape (..., 3).

    e1 = θ_d − θ (wrapped to (−π, π]), e2 = cθ(x_d − x) + sθ(y_d − y), e3 = cθ(y_d − y) − sθ(x_d − x).
    """
    p, r = np.asarray(pose, dtype=float), np.asarray(ref_pose, dtype=float)
    dx, dy, th = r[..., 0] - p[..., 0], r[..., 1] - p[..., 1], p[..., 2]
    c, s = np.cos(th), np.sin(th)
    return np.stack([wrap_angle(r[..., 2] - th), c * dx + s * dy, c * dy - s * dx], axis=-1)


def virtual_inputs(e1, u, *, v_d, omega_d) -> tuple:
    """τ = (ω_d − ω, v_d cos e1 − v) of (100) for u = (v, ω) (floats or arrays)."""
    v, om = u
    return (omega_d - om, v_d * np.cos(e1) - v)


def inputs_from_virtual(e1: float, tau: tuple, *, v_d: float, omega_d: float) -> tuple:
    """The wheel command u = (v, ω) that realises τ: v = v_d cos e1 − τ2, ω = ω_d − τ1 (plain floats)."""
    return (v_d * math.cos(e1) - tau[1], omega_d - tau[0])


def error_rates(e, u, d, *, v_d, omega_d) -> np.ndarray:
    """ė of (99) for errors e (..., 3), input u = (v, ω), slip d = (d1, d2), reference v_d, ω_d."""
    e = np.asarray(e, dtype=float)
    e1, e2, e3 = e[..., 0], e[..., 1], e[..., 2]
    v, om = u
    d1, d2 = d
    tau1, tau2 = virtual_inputs(e1, u, v_d=v_d, omega_d=omega_d)
    rot = (1.0 + d1) * om
    return np.stack(
        np.broadcast_arrays(-om * d1 + tau1, rot * e3 - v * d2 + tau2, -rot * e2 + v_d * np.sin(e1)),
        axis=-1,
    )


def error_matrix(e1: float, omega: float, d1: float, *, v_d: float) -> np.ndarray:
    """A(ρ1) of (101), shape (3, 3), with ρ1 = (v_d sinc e1, (1 + d1)ω)."""
    r11, r12 = v_d * sinc(float(e1)), (1.0 + d1) * omega
    return np.array([[0.0, 0.0, 0.0], [0.0, 0.0, r12], [r11, -r12, 0.0]])


def slip_matrix(u) -> np.ndarray:
    """F(ρ2) = diag(−ω, −v) of (101) for u = (v, ω): B F d is how the slips d enter (99)."""
    v, om = u
    return np.diag([-float(om), -float(v)])
