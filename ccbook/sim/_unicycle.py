"""The unicycle's tracking problem of chapters 7 and 8: reference model (98), errors (97), (100), (101).

Conventions (shared by chapters 7 and 8)
----------------------------------------
- Pose (plant state) ``(x, y, θ)`` [m, m, rad]; input ``u = (v, ω)`` [m/s, rad/s]; disturbance
  ``w = (d1, d2)``, the multiplicative slips of (96) (d1 on ω, d2 on v): the plant is
  :class:`ccbook.sim.plants._unicycle.Unicycle` (also importable from here).
- Tracking errors ``e = (e1, e2, e3)`` of (97); e1 is an angle and is returned in (−π, π] (the
  kinematics see e1 only through cos e1 and sin e1, so (99) is unchanged off the wrap).
- Virtual inputs ``τ = (τ1, τ2)`` of (100): τ1 acts on the heading, τ2 on the speed.

Notes
-----
Reference model (98): θ̇_d = ω_d, ẋ_d = v_d cos θ_d, ẏ_d = v_d sin θ_d. For a curve (x_d(t), y_d(t)),
v_d = √(ẋ_d² + ẏ_d²), ω_d = (ẋ_dÿ_d − ẏ_dẍ_d)/v_d², and θ_d = θ_d(0) + ∫ω_d with
θ_d(0) = atan2(ẏ_d(0), ẋ_d(0)); while v_d > 0 this is the continuous heading atan2(ẏ_d, ẋ_d). The
thesis prints θ_d = ∫₀ᵗω_d (θ_d(0) = 0), which does not reproduce its curves (the lemniscate starts
along +y: θ_d(0) = π/2, chapter 8's printed e1(0) = 1.5708).
Errors (97): e1 = θ_d − θ, e2 = cθ(x_d − x) + sθ(y_d − y), e3 = cθ(y_d − y) − sθ(x_d − x).
Error dynamics (99)-(100) are :mod:`ccbook.sim.plants._unicycle`'s. LPV form (101):
ė = A(ρ1)e + B(τ + F(ρ2)d) with A(ρ1) = [[0, 0, 0], [0, 0, ρ12], [ρ11, −ρ12, 0]], ρ11 = v_d sinc e1,
ρ12 = (1 + d1)ω, B = [[1, 0], [0, 1], [0, 0]], F(ρ2) = diag(−ω, −v).

Each formula is written once, as a kernel (:mod:`ccbook.sim._kernels`): the curves (:func:`curve`, a
reference's numbers are :class:`CurveModel`), the reference model (:func:`reference_model`), the
errors (:func:`pose_errors`, with :func:`wrap`) and the wheel command (:func:`wheels`). The laws and
monitors of chapters 7 and 8 call them compiled; the numpy helpers below call the same functions in
plain Python on arrays (they use numpy's elementwise functions, which numba compiles on floats).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_positive, as_vector
from ccbook.core._lru import Lru
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import kernel, python
from ccbook.sim.plants._unicycle import Unicycle, error_rates_kernel, virtual_kernel

__all__ = [
    "B",
    "Unicycle",
    "CurveModel",
    "curve",
    "reference_model",
    "wrap",
    "pose_errors",
    "wheels",
    "Reference",
    "Lemniscate",
    "Sine",
    "wrap_angle",
    "sinc",
    "tracking_errors",
    "pose_of_errors",
    "error_rates",
    "virtual_inputs",
    "inputs_from_virtual",
    "error_matrix",
    "slip_matrix",
]

B = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
_TWO_PI = 2.0 * math.pi
#: the code of each curve in ``CurveModel.kind``
CURVES = ("lemniscate", "sine")
_BOUNDS_KEPT = 8  # horizons whose bounds a reference keeps (Reference.bounds)


class CurveModel(NamedTuple):
    """The numbers of a reference curve: its kind (index in ``CURVES``), ω0, a, b and x_start."""

    kind: int
    omega0: float
    a: float
    b: float
    x_start: float


@kernel
def curve(ref, t):
    """(x, ẋ, ẍ, y, ẏ, ÿ) of the curve at t (a float; an array of times in plain Python).

    Lemniscate: x = a cos(ω0 t); sine: x = x_start + ω0 t; both y = b sin(2ω0 t).
    """
    w, b = ref.omega0, ref.b
    c2, s2 = np.cos(2.0 * w * t), np.sin(2.0 * w * t)
    y, dy, ddy = b * s2, 2.0 * b * w * c2, -4.0 * b * w * w * s2
    if ref.kind == 0:
        a = ref.a
        c1, s1 = np.cos(w * t), np.sin(w * t)
        return a * c1, -a * w * s1, -a * w * w * c1, y, dy, ddy
    one = t * 0.0 + 1.0
    return ref.x_start + w * t, w * one, 0.0 * one, y, dy, ddy


@kernel
def reference_model(ref, t):
    """(x_d, y_d, θ_d, v_d, ω_d) of (98) at t; θ_d = atan2(ẏ_d, ẋ_d) in (−π, π]."""
    x, dx, ddx, y, dy, ddy = curve(ref, t)
    v2 = dx * dx + dy * dy
    return x, y, np.arctan2(dy, dx), np.sqrt(v2), (dx * ddy - dy * ddx) / v2


@kernel
def wrap(a):
    """The angle a wrapped to (−π, π] (fmod is exact; a float, or an array in plain Python)."""
    r = np.fmod(a + math.pi, _TWO_PI)
    return r + _TWO_PI * (r <= 0.0) - math.pi


@kernel
def pose_errors(px, py, th, xd, yd, thd):
    """The errors (97) (e1, e2, e3) of the pose (px, py, th) from the reference pose (xd, yd, thd)."""
    c, s = np.cos(th), np.sin(th)
    dx, dy = xd - px, yd - py
    return wrap(thd - th), c * dx + s * dy, c * dy - s * dx


@kernel
def wheels(e1, tau1, tau2, v_d, omega_d):
    """The wheel command (v, ω) = (v_d cos e1 − τ2, ω_d − τ1) of (100) that realises τ = (τ1, τ2)."""
    return v_d * np.cos(e1) - tau2, omega_d - tau1


class Reference:
    """A reference curve (x_d(t), y_d(t)) and its reference model (98).

    Subclasses set ``kernel`` (a :class:`CurveModel`) and ``period`` (seconds after which v_d, ω_d
    repeat).
    """

    name = "reference"
    period = 1.0
    kernel: CurveModel

    def __call__(self, t: float) -> tuple[float, float, float, float, float]:
        """(x_d, y_d, θ_d, v_d, ω_d) at time t; θ_d in (−π, π]."""
        return tuple(float(v) for v in python(reference_model)(self.kernel, float(t)))

    def curve(self, t) -> tuple:
        """(x, ẋ, ẍ, y, ẏ, ÿ) on a time grid t of shape (N,): six arrays of shape (N,)."""
        t = np.asarray(t, dtype=float)
        return tuple(np.broadcast_to(v, t.shape) for v in python(curve)(self.kernel, t))

    def sample(self, t, *, heading: bool = True) -> dict:
        """The reference on a time grid: arrays ``x, y, theta`` (continuous, unwrapped), ``v``, ``omega``.

        ``heading=False`` leaves ``theta`` out (unwrapping is the costly part).
        """
        t = np.asarray(t, dtype=float)
        x, y, theta, v, omega = python(reference_model)(self.kernel, t)
        out = {"x": x, "y": y, "v": v, "omega": omega}
        if heading:
            out["theta"] = np.unwrap(theta) if t.ndim else theta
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
        kept = self.__dict__.get("_bounds")  # a umr design asks twice per slider move, ~3 ms each
        if kept is None:
            kept = self.__dict__["_bounds"] = Lru(_BOUNDS_KEPT)

        def compute():
            s = self.sample(np.linspace(0.0, self.period, int(points)), heading=False)
            p = self.sample(np.linspace(0.0, t_end, int(points)), heading=False)
            return {
                "v_min": float(s["v"].min()),
                "v_max": float(s["v"].max()),
                "omega_max": float(np.abs(s["omega"]).max()),
                "x": (float(p["x"].min()), float(p["x"].max())),
                "y": (float(p["y"].min()), float(p["y"].max())),
            }

        return dict(kept.get((t_end, int(points)), compute))


class Lemniscate(Reference):
    """x_d = a cos(ω0 t), y_d = b sin(2ω0 t) (section 7.5.1: a = b = 1, ω0 = 0.15).

    Parameters
    ----------
    omega0 : float
        ω0 [rad/s], positive: the period is 2π/ω0.
    a, b : float
        The half-widths along x and y [m], positive.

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
        self.kernel = CurveModel(0, self.omega0, self.a, self.b, 0.0)


class Sine(Reference):
    """x_d = x_start + ω0 t, y_d = b sin(2ω0 t) (section 7.5.2: x_start = 0, b = 1, ω0 = 0.15).

    Parameters
    ----------
    omega0 : float
        ω0 [rad/s], positive: x_d advances by ω0 per second.
    b : float
        The amplitude along y [m], positive.
    x_start : float
        x_d(0) [m].
    """

    name = "sine"

    def __init__(self, omega0: float = 0.15, b: float = 1.0, x_start: float = 0.0):
        self.omega0 = as_positive("omega0", omega0)
        self.b = as_positive("b", b)
        self.x_start = float(as_vector("x_start", x_start, 1)[0])
        self.period = math.pi / self.omega0
        self.kernel = CurveModel(1, self.omega0, 1.0, self.b, self.x_start)


def wrap_angle(a):
    """An angle (float or array) wrapped to (−π, π] (:func:`wrap`)."""
    if isinstance(a, float | int):
        return float(python(wrap)(float(a)))
    return python(wrap)(np.asarray(a, dtype=float))


def sinc(e1):
    """sin(e1)/e1 with sinc(0) = 1 (unnormalised; float or array)."""
    if isinstance(e1, float | int):
        return 1.0 if e1 == 0.0 else math.sin(e1) / e1
    return np.sinc(np.asarray(e1, dtype=float) / np.pi)


def tracking_errors(pose, ref_pose) -> np.ndarray:
    """The errors (97) e = (e1, e2, e3), shape (..., 3), from poses (x, y, θ) of shape (..., 3).

    :func:`pose_errors` on arrays: e1 = θ_d − θ (wrapped to (−π, π]), e2 = cθ(x_d − x) + sθ(y_d − y),
    e3 = cθ(y_d − y) − sθ(x_d − x).

    Parameters
    ----------
    pose : array_like, shape (..., 3)
        The robot's poses (x [m], y [m], θ [rad]).
    ref_pose : array_like, shape (..., 3)
        The reference poses (x_d, y_d, θ_d), broadcast against ``pose``.

    Returns
    -------
    ndarray, shape (..., 3)
        e = (e1 [rad], e2 [m], e3 [m]) of (97).
    """
    p, r = np.asarray(pose, dtype=float), np.asarray(ref_pose, dtype=float)
    e = python(pose_errors)(p[..., 0], p[..., 1], p[..., 2], r[..., 0], r[..., 1], r[..., 2])
    return np.stack(np.broadcast_arrays(*e), axis=-1)


def pose_of_errors(e, ref_pose) -> np.ndarray:
    """Invert (97): the poses (x, y, θ), shape (N, 3), with errors e (N, 3) from a reference pose (3,)."""
    e = np.atleast_2d(np.asarray(e, float))
    xd, yd, thd = ref_pose
    th = thd - e[:, 0]
    c, s = np.cos(th), np.sin(th)
    dx, dy = c * e[:, 1] - s * e[:, 2], s * e[:, 1] + c * e[:, 2]
    return np.column_stack([xd - dx, yd - dy, th])


def virtual_inputs(e1, u, *, v_d, omega_d) -> tuple:
    """τ = (ω_d − ω, v_d cos e1 − v) of (100) for u = (v, ω) (floats or arrays)."""
    v, om = u
    return python(virtual_kernel)(e1, v, om, v_d, omega_d)


def inputs_from_virtual(e1: float, tau: tuple, *, v_d: float, omega_d: float) -> tuple:
    """The wheel command u = (v, ω) that realises τ: v = v_d cos e1 − τ2, ω = ω_d − τ1 (:func:`wheels`)."""
    return tuple(float(v) for v in python(wheels)(e1, tau[0], tau[1], v_d, omega_d))


def error_rates(e, u, d, *, v_d, omega_d) -> np.ndarray:
    """ė of (99) for errors e (..., 3), input u = (v, ω), slip d = (d1, d2), reference v_d, ω_d.

    Parameters
    ----------
    e : array_like, shape (..., 3)
        The errors (e1, e2, e3) of (97).
    u : (v, omega)
        The robot's linear [m/s] and angular [rad/s] velocities (floats or arrays broadcast with ``e``).
    d : (d1, d2)
        The slips of (98).
    v_d, omega_d : float or array_like
        The reference's velocities.

    Returns
    -------
    ndarray, shape (..., 3)
        ė of (99).
    """
    e = np.asarray(e, dtype=float)
    rates = python(error_rates_kernel)(e[..., 0], e[..., 1], e[..., 2], *u, *d, v_d, omega_d)
    return np.stack(np.broadcast_arrays(*rates), axis=-1)


def error_matrix(e1: float, omega: float, d1: float, *, v_d: float) -> np.ndarray:
    """A(ρ1) of (101), shape (3, 3), with ρ1 = (v_d sinc e1, (1 + d1)ω)."""
    r11, r12 = v_d * sinc(float(e1)), (1.0 + d1) * omega
    return np.array([[0.0, 0.0, 0.0], [0.0, 0.0, r12], [r11, -r12, 0.0]])


def slip_matrix(u) -> np.ndarray:
    """F(ρ2) = diag(−ω, −v) of (101) for u = (v, ω): B F d is how the slips d enter (99)."""
    v, om = u
    return np.diag([-float(om), -float(v)])
