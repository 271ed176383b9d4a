"""The unicycle of chapters 7 and 8, in its two coordinates: the pose (96) and the tracking errors (99).

Notes
-----
**Pose, (96).** θ̇ = (1 + d1)ω, ẋ = (1 + d2)v cos θ, ẏ = (1 + d2)v sin θ, with the wheel command
u = (v, ω) saturated at (v_max, ω_max) by the robot's actuators and the multiplicative slips
w = (d1, d2), −1 < d_i ≤ d_max < 1 (d1 on ω, d2 on v). :class:`Unicycle` is the plant every
simulation of chapters 7 and 8 runs.

**Errors, (99)-(100).** ė1 = −ωd1 + τ1, ė2 = (1 + d1)ωe3 − vd2 + τ2, ė3 = −(1 + d1)ωe2 + v_d sin e1
with the virtual inputs τ1 = ω_d − ω, τ2 = v_d cos e1 − v of (100) (:func:`error_rates_kernel`, the one
implementation of (99)). :class:`TrackingErrorPlant` is the error model chapter 8 certifies: its input
is the τ a sampled law sends, the robot applies the wheel command v = v_d cos e1 − τ2, ω = ω_d − τ1,
saturated, and the reference speeds (v_d, ω_d) are constant parameters of the plant (the falsification
harness takes them at the corners of the LPV box of (104)).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_scalar, as_vector
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelPlant, kernel

__all__ = [
    "Unicycle",
    "UnicycleModel",
    "unicycle_rhs",
    "TrackingErrorPlant",
    "TrackingErrorModel",
    "tracking_error_rhs",
    "error_rates_kernel",
    "virtual_kernel",
]


@kernel
def unicycle_rhs(plant, t, x, u, w, dx):
    """(96) at the pose x = (x, y, θ) for the wheel command u saturated at (v_max, ω_max), into ``dx``."""
    vm, wm = plant.v_max, plant.omega_max
    v, om = u[0], u[1]
    v = vm if v > vm else (-vm if v < -vm else v)
    om = wm if om > wm else (-wm if om < -wm else om)
    sp = (1.0 + w[1]) * v
    th = x[2]
    dx[0] = sp * math.cos(th)
    dx[1] = sp * math.sin(th)
    dx[2] = (1.0 + w[0]) * om


class UnicycleModel(NamedTuple):
    """The numbers of :class:`Unicycle`: the wheel limits (∞ for none)."""

    v_max: float
    omega_max: float
    rhs = unicycle_rhs


def _limits(u_max) -> tuple[float, float] | None:
    if u_max is None:
        return None
    lim = as_vector("u_max", u_max, 2)
    if np.any(lim <= 0):
        raise InvalidInput("u_max", u_max, "must be positive (v_max, ω_max)")
    return float(lim[0]), float(lim[1])


class Unicycle(KernelPlant):
    """The perturbed unicycle kinematics (96): pose (x, y, θ), u = (v, ω), w = (d1, d2).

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
        self.u_max = _limits(u_max)
        self.kernel = UnicycleModel(*(self.u_max or (math.inf, math.inf)))


@kernel
def virtual_kernel(e1, v, om, v_d, omega_d):
    """τ = (ω_d − ω, v_d cos e1 − v) of (100) (floats; arrays in plain Python)."""
    return omega_d - om, v_d * np.cos(e1) - v


@kernel
def error_rates_kernel(e1, e2, e3, v, om, d1, d2, v_d, omega_d):  # noqa: PLR0917 (numba kernel)
    """ė of (99) for the applied wheel speeds (v, ω), the slips (d1, d2) and the reference speeds."""
    tau1, tau2 = virtual_kernel(e1, v, om, v_d, omega_d)
    rot = (1.0 + d1) * om
    return -om * d1 + tau1, rot * e3 - v * d2 + tau2, -rot * e2 + v_d * np.sin(e1)


@kernel
def tracking_error_rhs(plant, t, x, u, w, dx):
    """(99) at the errors x = e for the virtual input u = τ: the wheel command of (100), saturated."""
    e1 = x[0]
    wm, vm = plant.omega_max, plant.v_max
    om = min(max(plant.omega_d - u[0], -wm), wm)
    v = min(max(plant.v_d * np.cos(e1) - u[1], -vm), vm)
    dx[0], dx[1], dx[2] = error_rates_kernel(e1, x[1], x[2], v, om, w[0], w[1], plant.v_d, plant.omega_d)


class TrackingErrorModel(NamedTuple):
    """The numbers of :class:`TrackingErrorPlant`: the reference speeds and the wheel limits."""

    v_d: float
    omega_d: float
    v_max: float
    omega_max: float
    rhs = tracking_error_rhs


class TrackingErrorPlant(KernelPlant):
    """The tracking errors (99) of a reference of constant speeds: e = (e1, e2, e3), u = τ, w = (d1, d2).

    Parameters
    ----------
    v_d, omega_d : float
        The reference speeds (v_d > 0: an arc of a circle, or a line for ω_d = 0).
    u_max : (float, float)
        Wheel limits (v_max, ω_max): the robot applies (100) saturated.
    """

    n, p, q = 3, 2, 2

    def __init__(self, v_d: float, omega_d: float, *, u_max):
        self.v_d, self.omega_d = as_scalar("v_d", v_d), as_scalar("omega_d", omega_d)
        lim = _limits(u_max)
        if lim is None:
            raise InvalidInput("u_max", u_max, "the error plant needs the wheel limits (v_max, ω_max)")
        self.u_max = lim
        self.kernel = TrackingErrorModel(self.v_d, self.omega_d, *lim)
