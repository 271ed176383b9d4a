"""The compiled (numba) form of the unicycle's equations (96)-(98), (100): the fast path of chapters 7, 8.

:mod:`ccbook.sim.unicycle` is the reference implementation (readable Python on floats, used by the
generic engine :func:`ccbook.sim.engine.simulate`); this module holds the same equations as
``numba.njit`` functions, which the compiled closed loops of :mod:`ccbook.methods.ism.unit_vector_loop`
and :mod:`ccbook.methods.sampled.tracking_loop` call at every step. Each function repeats the
reference's floating-point operations in the same order (the agreement tests compare the two loops).

Importing this module imports numba; only the loops import it, when a run needs them. The functions
are compiled on first use and cached on disk (``cache=True``).

Notes
-----
Reference model (98) from the curve's derivatives: θ_d = atan2(ẏ_d, ẋ_d), v_d = √(ẋ_d² + ẏ_d²),
ω_d = (ẋ_dÿ_d − ẏ_dẍ_d)/v_d². Errors (97): e1 = θ_d − θ wrapped to (−π, π],
e2 = cθ(x_d − x) + sθ(y_d − y), e3 = cθ(y_d − y) − sθ(x_d − x). Wheel command (100):
v = v_d cos e1 − τ2, ω = ω_d − τ1. Kinematics (96) with the wheels saturated at (v_max, ω_max), one
explicit Euler step x ← x + dt·f.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["curve_table", "reference_model", "wrap", "pose_errors", "wheels", "euler_step", "blown_up"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_BLOW_UP = 1e8  # the engine's divergence level (ccbook.sim.engine)


def curve_table(reference, steps: int, dt: float) -> np.ndarray:
    """The curve (x, ẋ, ẍ, y, ẏ, ÿ) at t_k = k·dt, k < steps, shape (6, steps) (numpy, not compiled).

    ``reference.curve`` is the one implementation of the curve (shared with the reference path).
    """
    return np.vstack(reference.curve(np.arange(steps) * dt))


@numba.njit(cache=True)
def reference_model(curve, k):
    """(x_d, y_d, θ_d, v_d, ω_d) of (98) at column k of the curve table (6, steps)."""
    dx, ddx, dy, ddy = curve[1, k], curve[2, k], curve[4, k], curve[5, k]
    v2 = dx * dx + dy * dy
    return curve[0, k], curve[3, k], math.atan2(dy, dx), math.sqrt(v2), (dx * ddy - dy * ddx) / v2


@numba.njit(cache=True)
def wrap(a):
    """The angle a wrapped to (−π, π], as :func:`ccbook.sim.unicycle.wrap_angle` (fmod is exact)."""
    r = np.fmod(a + _PI, _TWO_PI)
    return (r + _TWO_PI if r <= 0.0 else r) - _PI


@numba.njit(cache=True)
def pose_errors(px, py, th, xd, yd, thd):
    """The errors (97) (e1, e2, e3) of the pose (px, py, th) from the reference pose (xd, yd, thd)."""
    c, s = math.cos(th), math.sin(th)
    dx, dy = xd - px, yd - py
    return wrap(thd - th), c * dx + s * dy, c * dy - s * dx


@numba.njit(cache=True)
def wheels(e1, tau1, tau2, vd, omd):
    """The wheel command (v, ω) of (100) that realises τ = (τ1, τ2)."""
    return vd * math.cos(e1) - tau2, omd - tau1


@numba.njit(cache=True)
def euler_step(x, v, om, d1, d2, v_max, om_max, dt, out):
    """One Euler step of (96) from pose x (3,) into out (3,); wheels saturated when v_max > 0."""
    if v_max > 0.0:
        v = v_max if v > v_max else (-v_max if v < -v_max else v)
        om = om_max if om > om_max else (-om_max if om < -om_max else om)
    sp = (1.0 + d2) * v
    th = x[2]
    out[0] = x[0] + dt * (sp * math.cos(th))
    out[1] = x[1] + dt * (sp * math.sin(th))
    out[2] = th + dt * ((1.0 + d1) * om)


@numba.njit(cache=True)
def blown_up(x):
    """The engine's divergence test: some |x_i| ≥ 1e8 or NaN."""
    for v in x:
        if not abs(v) < _BLOW_UP:
            return True
    return False
