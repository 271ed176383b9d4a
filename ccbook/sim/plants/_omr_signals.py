"""The time signals of section 6.4: the references r_j(t) of the OMR and its perturbation w(t).

:class:`TanhSteps` (a smooth step sequence) is kernel data of the plant
(:class:`~ccbook.sim.plants._omr.OmrPlant` evaluates ẋ_rj = r_j(t) − q_j with :func:`steps_value`);
:class:`OmrPerturbation` is a disturbance kernel (:mod:`ccbook.sim._kernels`). Both call the same
functions in the compiled loops and in plain Python.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelDisturbance, kernel, python

__all__ = ["TanhSteps", "StepsModel", "steps_value", "OmrPerturbation", "PerturbationModel"]


@kernel
def _tanh(x):
    """The hyperbolic tangent, without the call where it rounds to ±1 (|x| > 22: 1 − tanh|x| < 2⁻⁶³)."""
    if x > 22.0:
        return 1.0
    if x < -22.0:
        return -1.0
    return math.tanh(x)


@kernel
def steps_value(ref, t):
    """r(t) = A(1 + Σ s_k) + Σ_k (A s_k) tanh(ωt − n_k ϕ) of :class:`TanhSteps` (its ``kernel``)."""
    wt = ref.omega * t
    value = ref.base
    for i in range(len(ref.scale)):
        value += ref.scale[i] * _tanh(wt - ref.shift[i])
    return value


class StepsModel(NamedTuple):
    """The numbers of :class:`TanhSteps`: A(1 + Σ s_k), ω, and per step A s_k and n_k ϕ.

    The steps are tuples of floats (no arrays: the plant reads them without reference counting); a
    reference without steps has the one term 0 · tanh(ωt), which adds exactly nothing.
    """

    base: float
    omega: float
    scale: tuple
    shift: tuple


class TanhSteps:
    """r(t) = A[c + Σ_k s_k (1 + tanh(ωt − n_k ϕ))], the smooth step sequences of section 6.4.

    Parameters
    ----------
    amplitude : float
        A (the printed 0.3).
    omega, phi : float
        ω > 0 and ϕ ≥ 0 (printed 20 and 200): step k is centred at t_k = n_k ϕ/ω and lasts about 2/ω.
    steps : sequence of (sign, n)
        s_k = ±1 and the multiple n_k of ϕ; c = 1 as printed (no steps: the constant r = A).
    """

    def __init__(self, amplitude: float, omega: float, phi: float, *, steps):
        if not math.isfinite(amplitude):
            raise InvalidInput("amplitude", amplitude, "must be finite")
        if not math.isfinite(omega) or omega <= 0:
            raise InvalidInput("omega", omega, "must be positive (the reference speed ω)")
        if not math.isfinite(phi) or phi < 0:
            raise InvalidInput("phi", phi, "must be ≥ 0 (the step offset ϕ)")
        self.amplitude, self.omega, self.phi = float(amplitude), float(omega), float(phi)
        self.steps = tuple((float(s), float(n)) for s, n in steps)
        self._shifts = tuple((s, n * self.phi) for s, n in self.steps)
        # r = A(1 + Σ s_k) + Σ (A s_k) tanh(ωt − n_k ϕ), precomputed for the per-step call
        base = self.amplitude * (1.0 + sum(s for s, _ in self.steps))
        terms = [(self.amplitude * s, c) for s, c in self._shifts] or [(0.0, 0.0)]
        self.kernel = StepsModel(base, self.omega, *(tuple(column) for column in zip(*terms)))

    def __call__(self, t: float) -> float:
        """r(t), by the kernel :func:`steps_value` in plain Python."""
        return python(steps_value)(self.kernel, float(t))

    def values(self, t) -> np.ndarray:
        """R at the times ``t`` (vectorised).

        Parameters
        ----------
        t : float or array_like
            Times [s].

        Returns
        -------
        ndarray
            r(t), the shape of ``t``.
        """
        wt = self.omega * np.asarray(t, float)
        return self.amplitude * (1.0 + sum(s * (1.0 + np.tanh(wt - c)) for s, c in self._shifts))

    def switch_times(self) -> np.ndarray:
        """The step centres t_k = n_k ϕ/ω [s].

        Returns
        -------
        ndarray
            t_k [s], in increasing order.
        """
        return np.array([c / self.omega for _, c in self._shifts])

    def bound(self) -> float:
        """sup_t |r(t)|: the largest |A(1 + Σ_{k≤m} 2s_k)| over the plateaus m (steps well apart).

        Returns
        -------
        float
        """
        level, out = 1.0, 1.0
        for s, _ in sorted(self.steps, key=lambda step: step[1]):
            level += 2 * s
            out = max(out, abs(level))
        return abs(self.amplitude) * out

    def peak_rate(self) -> float:
        """sup_t |ṙ(t)| = |A| ω (the slope of one tanh at its centre, steps well apart).

        Returns
        -------
        float
        """
        return abs(self.amplitude) * self.omega


@kernel
def perturbation_value(dist, t, x, w):
    """w_j = scale·(bias_j + amp_j sin(freq_j t + phase_j)), j = 1, 2, 3, into ``w``."""
    for j in range(3):
        bias, amp, freq, phase = dist.terms[j]
        w[j] = dist.scale * (bias + amp * math.sin(freq * t + phase))


class PerturbationModel(NamedTuple):
    """The numbers of :class:`OmrPerturbation`: three (bias, amplitude, frequency, phase) and the scale."""

    terms: tuple
    scale: float
    value = perturbation_value


class OmrPerturbation(KernelDisturbance):
    """w_j(t) = scale·(bias_j + amp_j sin(freq_j t + phase_j)), j = x, y, θ (section 6.4).

    Parameters
    ----------
    terms : sequence of three (bias, amplitude, frequency, phase)
    scale : float
        Multiplies all three (1 = as printed).
    """

    q = 3

    def __init__(self, terms, scale: float = 1.0):
        self.terms = tuple(tuple(float(v) for v in term) for term in terms)
        if len(self.terms) != 3 or any(len(term) != 4 for term in self.terms):
            raise InvalidInput("terms", terms, "needs three (bias, amplitude, frequency, phase)")
        if not math.isfinite(scale) or scale < 0:
            raise InvalidInput("scale", scale, "must be a finite number ≥ 0")
        self.scale = float(scale)
        self.kernel = PerturbationModel(self.terms, self.scale)

    def bounds(self) -> np.ndarray:
        """sup_t |w_j| = scale·(|bias_j| + |amp_j|), shape (3,).

        Returns
        -------
        ndarray, shape (3,)
        """
        return self.scale * np.array([abs(b) + abs(a) for b, a, _, _ in self.terms])
