"""The compiled closed loop of chapter 7: the unicycle (96) under the unit-vector ISM law (106)-(116).

The fast path of :meth:`ccbook.methods.ism.unit_vector.TrackingIsm.simulate`; the reference is the generic
engine :func:`ccbook.sim.engine.simulate` driving :class:`~ccbook.methods.ism.unit_vector.TrackingIsm`
and :class:`~ccbook.sim.unicycle.Unicycle` (same record; ``tests/test_kernels.py`` compares them for
every mode). The plant, reference and error equations are those of :mod:`ccbook.sim.unicycle_kernel`;
:func:`ism_tau` is the law. Imports numba (only when a run needs it).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ccbook.sim.unicycle_kernel import blown_up, euler_step, pose_errors, reference_model, wheels

__all__ = ["ism_tau", "ism_loop", "MODE_CODES", "SIGNALS"]

#: the integer code of each mode of :data:`ccbook.methods.ism.unit_vector.MODES` inside the kernel
MODE_CODES = {"ism-continuous": 0, "ism": 1, "linear": 2}
#: the signals the loop records, in the order of its ``sig`` columns (those of ``TrackingIsm``)
SIGNALS = ("e1", "e2", "e3", "s1", "s2", "u0_1", "u0_2", "uI_1", "uI_2")


@numba.njit(cache=True)
def ism_tau(e, K, GA0, u0max, gain, mode, eps, dt, e0, integral, sig):
    """τ = σ(Ke) + u_I of (106), (109)/(116), updating the integral of (107) by one Euler step.

    Parameters
    ----------
    e : ndarray, shape (3,)
        The errors (97).
    K, GA0 : ndarray, shape (2, 3)
        The gain (113) and G A0 of (107) (G = Bᵀ).
    u0max : ndarray, shape (2,)
    gain : ndarray, shape (3,)
        (κ, F_max, A_max) of (110).
    mode : int
        0 (116), 1 (109), 2 u0 = Ke alone (:data:`MODE_CODES`).
    eps, dt : float
        ε of (116); the law's step for the integral.
    e0, integral : ndarray, shape (3,), (2,)
        e(0) (set by the caller) and ∫(G A0 e + u0) so far (updated in place).
    sig : ndarray, shape (9,)
        Filled with :data:`SIGNALS`.

    Returns
    -------
    (float, float)
        τ = (τ1, τ2).
    """
    a1 = K[0, 0] * e[0] + K[0, 1] * e[1] + K[0, 2] * e[2]
    a2 = K[1, 0] * e[0] + K[1, 1] * e[1] + K[1, 2] * e[2]
    sig[0], sig[1], sig[2] = e[0], e[1], e[2]
    if mode == 2:
        sig[3], sig[4], sig[5], sig[6], sig[7], sig[8] = 0.0, 0.0, a1, a2, 0.0, 0.0
        return a1, a2
    m1, m2 = u0max[0], u0max[1]
    u1 = m1 if a1 > m1 else (-m1 if a1 < -m1 else a1)
    u2 = m2 if a2 > m2 else (-m2 if a2 < -m2 else a2)
    s1 = e[0] - e0[0] - integral[0]
    s2 = e[1] - e0[1] - integral[1]
    integral[0] += dt * (GA0[0, 0] * e[0] + GA0[0, 1] * e[1] + GA0[0, 2] * e[2] + u1)
    integral[1] += dt * (GA0[1, 0] * e[0] + GA0[1, 1] * e[1] + GA0[1, 2] * e[2] + u2)
    zeta = gain[0] + gain[1] + gain[2] * math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    norm = math.sqrt(s1 * s1 + s2 * s2)
    if mode == 1:
        scale = -zeta / norm if norm > 0.0 else 0.0
    else:
        scale = -zeta / (norm + eps)
    i1, i2 = scale * s1, scale * s2
    sig[3], sig[4], sig[5], sig[6], sig[7], sig[8] = s1, s2, u1, u2, i1, i2
    return u1 + i1, u2 + i2


@numba.njit(cache=True)
def ism_loop(x0, curve, W, K, GA0, u0max, gain, mode, eps, law_dt, limits, dt, X, U, S):
    """Euler steps of (96) under (106) for the rows of ``curve``; returns (recorded states, diverged).

    Parameters
    ----------
    x0 : ndarray, shape (3,)
    curve : ndarray, shape (6, steps)
        :func:`ccbook.sim.unicycle_kernel.curve_table`.
    W : ndarray, shape (steps + 1, 2)
        The slips (d1, d2) at t_k.
    K, GA0, u0max, gain, mode, eps, law_dt
        As :func:`ism_tau`.
    limits : ndarray, shape (2,)
        (v_max, ω_max) of the plant; (−1, −1) for none.
    dt : float
    X, U, S : ndarray, shapes (steps + 1, 3), (steps + 1, 2), (steps + 1, 9)
        Filled with the poses, wheel commands and signals.
    """
    steps = curve.shape[1]
    X[0] = x0
    e = np.empty(3)
    e0 = np.empty(3)
    integral = np.zeros(2)
    for k in range(steps):
        xd, yd, thd, vd, omd = reference_model(curve, k)
        e[0], e[1], e[2] = pose_errors(X[k, 0], X[k, 1], X[k, 2], xd, yd, thd)
        if k == 0:
            e0[:] = e
        tau1, tau2 = ism_tau(e, K, GA0, u0max, gain, mode, eps, law_dt, e0, integral, S[k])
        v, om = wheels(e[0], tau1, tau2, vd, omd)
        U[k, 0], U[k, 1] = v, om
        euler_step(X[k], v, om, W[k, 0], W[k, 1], limits[0], limits[1], dt, X[k + 1])
        if not k & 63 and blown_up(X[k + 1]):
            return k + 2, True
    return steps + 1, False
