"""The OMR's right-hand side (91a), references and perturbation of section 6.4, compiled with numba.

The fast path of case ``omr``: :class:`~ccbook.sim.omr.OmrPlant`, :class:`~ccbook.sim.omr.TanhSteps`
and :class:`~ccbook.sim.omr.OmrPerturbation` stay the readable **reference** implementation (the
generic engine steps them; any callable reference or disturbance works there). This module packs
their coefficients into arrays (:func:`plant_arrays`) and evaluates the same equations in
``numba.njit(cache=True)`` functions, which a compiled closed loop calls once per step.

Notes
-----
Each expression is written in the same order of floating-point operations as the Python class it
mirrors (no fast-math, no fused multiply-add), so one step gives the same bits as the reference:

    ẍ = c1 ẋ − k1 θ̇ ẏ + g1 (σ(τ1) + w1),   ÿ = c2 ẏ + k2 θ̇ ẋ + g2 (σ(τ2) + w2),
    θ̈ = c3 θ̇ + g3 (σ(τ3) + w3),             ẋ_rj = r_j(t) − q_j,

with c_j = −(1 + δ_I) × damping of (91a), g_j = 1/M_j, k_j = a2/M_j, σ the saturation at τ_max,j,
r_j(t) = A(1 + Σ s_k) + Σ A s_k tanh(ωt − n_k ϕ) and w_j = scale·(b_j + a_j sin(f_j t + φ_j)).
Importing this module imports numba; the package imports it only when a compiled run is asked for.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.sim.omr import OmrPerturbation, OmrPlant, TanhSteps

__all__ = ["PlantArrays", "plant_arrays", "reference", "perturbation", "omr_rhs"]


class PlantArrays(NamedTuple):
    """The coefficients of one OMR run, as the compiled functions take them.

    Attributes
    ----------
    coef : ndarray, shape (11,)
        (c1, c2, c3, g1, g2, g3, k1, k2, τ_max,1, τ_max,2, τ_max,3) of the module notes.
    ref : ndarray, shape (3, 3)
        Per axis (A(1 + Σ s_k), ω, the number of steps) of the reference r_j.
    ref_terms : ndarray, shape (3, m, 2)
        Per axis and step (A s_k, n_k ϕ) (m the most steps of an axis; the rest is padding).
    w_terms : ndarray, shape (3, 4)
        Per axis (bias, amplitude, frequency, phase) of the perturbation.
    w_scale : float
        The perturbation's scale.
    """

    coef: np.ndarray
    ref: np.ndarray
    ref_terms: np.ndarray
    w_terms: np.ndarray
    w_scale: float


def plant_arrays(plant: OmrPlant, disturbance: OmrPerturbation) -> PlantArrays:
    """Pack an :class:`OmrPlant` with :class:`TanhSteps` references and an :class:`OmrPerturbation`.

    Raises
    ------
    InvalidInput
        If a reference is not a :class:`TanhSteps` or the disturbance not an :class:`OmrPerturbation`
        (those run only through the generic engine).
    """
    if not all(isinstance(ref, TanhSteps) for ref in plant.references):
        raise InvalidInput("references", plant.references, "the compiled loop needs three TanhSteps")
    if not isinstance(disturbance, OmrPerturbation):
        raise InvalidInput("disturbance", disturbance, "the compiled loop needs an OmrPerturbation")
    coef = np.array(plant._c + plant._g + plant._k + plant.tau_max, dtype=float)
    refs = plant.references
    ref = np.array([(r._base, r.omega, len(r._terms)) for r in refs], dtype=float)
    width = max(1, max(len(r._terms) for r in refs))
    ref_terms = np.zeros((3, width, 2))
    for j, r in enumerate(refs):
        if r._terms:
            ref_terms[j, : len(r._terms)] = r._terms
    w_terms = np.array(disturbance.terms, dtype=float)
    return PlantArrays(coef, ref, ref_terms, w_terms, disturbance.scale)


@numba.njit(cache=True)
def _tanh(x):
    """The hyperbolic tangent, without the call where it rounds to ±1 (|x| > 22: 1 − tanh|x| < 2⁻⁶³)."""
    if x > 22.0:
        return 1.0
    if x < -22.0:
        return -1.0
    return math.tanh(x)


@numba.njit(cache=True)
def reference(t, j, ref, ref_terms):
    """r_j(t) of section 6.4 for axis ``j`` (as :meth:`TanhSteps.__call__`)."""
    wt = ref[j, 1] * t
    value = ref[j, 0]
    for i in range(int(ref[j, 2])):
        value += ref_terms[j, i, 0] * _tanh(wt - ref_terms[j, i, 1])
    return value


@numba.njit(cache=True)
def perturbation(t, w_terms, w_scale, out):
    """w(t) of section 6.4 into ``out`` (shape (3,)), as :meth:`OmrPerturbation.__call__`."""
    for j in range(3):
        out[j] = w_scale * (w_terms[j, 0] + w_terms[j, 1] * math.sin(w_terms[j, 2] * t + w_terms[j, 3]))


@numba.njit(cache=True)
def _sat(v, m):
    return m if v > m else (-m if v < -m else v)


@numba.njit(cache=True)
def omr_rhs(t, z, u, w, coef, ref, ref_terms, out):
    """ż of (91a) with the integral states of (94) into ``out`` (shape (9,)), as :meth:`OmrPlant.__call__`.

    Parameters
    ----------
    t : float
    z : ndarray, shape (9,)
        (x, ẋ, x_r1, y, ẏ, x_r2, θ, θ̇, x_r3).
    u, w : ndarray, shape (3,)
        The input τ (saturated here) and the perturbation.
    coef, ref, ref_terms : ndarray
        From :func:`plant_arrays`.
    out : ndarray, shape (9,)
    """
    xd, yd, thd = z[1], z[4], z[7]
    s1 = _sat(u[0], coef[8])
    s2 = _sat(u[1], coef[9])
    s3 = _sat(u[2], coef[10])
    out[0] = xd
    out[1] = coef[0] * xd - coef[6] * thd * yd + coef[3] * (s1 + w[0])
    out[2] = reference(t, 0, ref, ref_terms) - z[0]
    out[3] = yd
    out[4] = coef[1] * yd + coef[7] * thd * xd + coef[4] * (s2 + w[1])
    out[5] = reference(t, 1, ref, ref_terms) - z[3]
    out[6] = thd
    out[7] = coef[2] * thd + coef[5] * (s3 + w[2])
    out[8] = reference(t, 2, ref, ref_terms) - z[6]
