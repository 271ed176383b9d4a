"""One step of the ISM law (14) with (16), (18)/(25) and (19), compiled with numba.

The fast path of the compiled closed loops: :class:`~ccbook.methods.ism.law.IsmController` is the
readable **reference** implementation (the generic engine steps it, notebooks teach it line by line);
:func:`ism_coefficients` packs the same design data into one array and :func:`ism_step` evaluates the
same law in a ``numba.njit(cache=True)`` function, in the same order of floating-point operations.

Notes
-----
With the extended state z (shape (N,)), v = Kz, u0 = σ(v) at level u0max, the sliding variable (16)
and its Euler-accumulated integral are

    s_k = G z_k − G z_0 − I_k,   I_{k+1} = I_k + dt (GĀ z_k + GB̄ u0_k + GF r),

the gain (19) is ρ = α + w̄ + c‖z‖ and u_I = −ρ sgn(GB̄) sign(s) (18), or −ρ sgn(GB̄) s/(|s| + τ) (25);
u = u0 + u_I (14). Mode "linear" sends u = v. ‖z‖ is computed as ``math.hypot`` computes it (the
squares split exactly by Veltkamp–Dekker, a compensated sum, the square root with one differential
correction): a plain √(Σ z_i²) differs from it in the last bit for about one z in five, and the
continuous law (25) at the OMR's gains amplifies such bits into visible differences within seconds.
Importing this module imports numba; the package imports it only when a compiled run is asked for.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.methods.ism.law import IsmGain
from ccbook.validation import as_matrix, as_positive

__all__ = ["MODES", "ism_coefficients", "norm", "ism_start", "ism_step"]

#: The law's modes, in the order of their code in the coefficient array.
MODES = ("ism", "ism-continuous", "linear")


def ism_coefficients(K, G, Abar, *, Bbar, F, r, u0max, gain: IsmGain, dt, mode="ism", tau=0.02):
    """The coefficients of :func:`ism_step`, from the arguments of :class:`IsmController`.

    Returns
    -------
    ndarray, shape (3N + 10,)
        K, G, GĀ (N each), then GB̄, GF r, u0max, α, w̄, c, sgn(GB̄), dt, τ and the index of ``mode``
        in ``MODES``.
    """
    if mode not in MODES:
        raise InvalidInput("mode", mode, "must be 'ism', 'ism-continuous' or 'linear'")
    K, G = as_matrix("K", K, (1, None)), as_matrix("G", G, (1, None))
    gb = float((G @ Bbar)[0, 0])
    scalars = (
        gb,
        float((G @ F)[0, 0]) * float(r),
        as_positive("u0max", u0max),
        gain.alpha,
        gain.w_bar,
        gain.c,
        1.0 if gb > 0 else -1.0,
        as_positive("dt", dt),
        as_positive("tau", tau),
        float(MODES.index(mode)),
    )
    return np.concatenate([K[0], G[0], (G @ Abar)[0], scalars])


@numba.njit(cache=True)
def _dot(coef, offset, z):
    acc = coef[offset] * z[0]
    for i in range(1, z.shape[0]):
        acc += coef[offset + i] * z[i]
    return acc


@numba.njit(cache=True)
def _split(x):
    t = x * 134217729.0  # 2^27 + 1
    hi = t - (t - x)
    return hi, x - hi


@numba.njit(cache=True)
def _square(x, y):
    """x·y as hi + lo exactly (Dekker's product)."""
    xh, xl = _split(x)
    yh, yl = _split(y)
    p = xh * yh
    q = xh * yl + xl * yh
    hi = p + q
    return hi, p - hi + q + xl * yl


@numba.njit(cache=True)
def norm(z):
    """‖z‖ (z of shape (N,)), bit for bit as ``math.hypot(*z)`` (module notes)."""
    big = 0.0
    for v in z:
        if math.isinf(v):
            return math.inf
        big = max(big, abs(v))
    for v in z:
        if math.isnan(v):
            return math.nan
    if big == 0.0 or z.shape[0] == 1:
        return big
    unit = 1.0
    exponent = math.frexp(big)[1]
    if exponent < -1023:  # 2⁻ᵉ would overflow: scale the subnormals up by 1/DBL_MIN first, as hypot does
        unit = 2.2250738585072014e-308
        exponent = math.frexp(big / unit)[1]
    scale = math.ldexp(1.0, -exponent)
    total, frac1, frac2 = 1.0, 0.0, 0.0
    for v in z:
        x = abs(v) / unit * scale
        hi, lo = _square(x, x)
        s = total + hi
        frac2 += (total - s) + hi
        total = s
        frac1 += lo
    h = math.sqrt(total - 1.0 + (frac1 + frac2))
    hi, lo = _square(-h, h)
    s = total + hi
    frac2 += (total - s) + hi
    frac1 += lo
    h += (s - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return unit * (h / scale)


@numba.njit(cache=True)
def ism_start(z, coef):
    """G z(0), the constant of (16) (z of shape (N,), ``coef`` from :func:`ism_coefficients`)."""
    return _dot(coef, z.shape[0], z)


@numba.njit(cache=True)
def ism_step(z, coef, gz0, integral):
    """One call of the law at the extended state z, shape (N,).

    Parameters
    ----------
    z : ndarray, shape (N,)
    coef : ndarray, shape (3N + 10,)
        From :func:`ism_coefficients`.
    gz0 : float
        :func:`ism_start` at the first state.
    integral : float
        The integral of (16) so far (0 at the start).

    Returns
    -------
    tuple of float
        (u, s, u_0, u_I, the integral after this step); ``u_0`` is σ(Kz) (Kz in mode "linear").
    """
    n = z.shape[0]
    v = _dot(coef, 0, z)
    b = 3 * n
    if coef[b + 9] == 2.0:
        return v, 0.0, v, 0.0, integral
    m = coef[b + 2]
    u0 = m if v > m else (-m if v < -m else v)
    s = _dot(coef, n, z) - gz0 - integral
    integral += coef[b + 7] * (_dot(coef, 2 * n, z) + coef[b] * u0 + coef[b + 1])
    rho = coef[b + 3] + coef[b + 4] + coef[b + 5] * norm(z)
    if coef[b + 9] == 0.0:
        sgn = 1.0 if s > 0 else (-1.0 if s < 0 else 0.0)
        u_i = -rho * coef[b + 6] * sgn
    else:
        u_i = -rho * coef[b + 6] * s / (abs(s) + coef[b + 8])
    return u0 + u_i, s, u0, u_i, integral
