"""The three-wheeled omnidirectional mobile robot (OMR) of chapter 6: model (90)–(91) and its plant.

(90) is M ξ̈ + C(ξ̇) ξ̇ + D ξ̇ = σ(τ) + w with ξ = (x, y, θ). :class:`OmrModel` builds M, C, D, E
from Table 1's parameters and the subsystems (93); :class:`OmrPlant` simulates the full model
(Coriolis coupling included) with the integral states of (94), in plain floats.

:class:`OmrPlant`, :class:`TanhSteps` and :class:`OmrPerturbation` are the readable reference
implementation that the generic engine steps; case ``omr`` runs its own loop through the compiled
fast path of :mod:`ccbook.sim.omr_kernel`, which evaluates the same expressions bit for bit.

Notes
-----
With a1 = I2 + J_m r_e², a2 = (2/r²) a1, a3 = r_e²(k_a k_b/R_a + k_v) and the wheel matrix E of
(90), EEᵀ = diag(3/2, 3/2, 3L²)/r² (the three wheels sit at 120°), so M = M_r + a1 EEᵀ and
D = a3 EEᵀ are diagonal: M = diag(M1, M2, M3) with M1 = M2 = m1 + 3m2 + 3a1/(2r²) and
M3 = 3m2L² + I1 + 3I3 + 3a1L²/r², as printed under (91). (91a) is then

    ẍ = −(3a3/(2r²M1)) ẋ − (a2/M1) θ̇ ẏ + (σ(τ1) + w1)/M1,
    ÿ = −(3a3/(2r²M2)) ẏ + (a2/M2) θ̇ ẋ + (σ(τ2) + w2)/M2,
    θ̈ = −(3L²a3/(r²M3)) θ̇ + (σ(τ3) + w3)/M3.

The printed C(ξ̇) = (4/r²)(I2 + J_m r_e²) θ̇ B has twice the coefficient a2 that f of (91a) uses;
the plant follows (91a) (and (93), which is built from it). The printed a3 = r_e² t[…] has a stray
"t". The Coriolis terms ∓a2 θ̇ ẏ, ±a2 θ̇ ẋ are, in the input units of (94), bounded by
a2 v̄ ω̄ while |ẋ|, |ẏ| ≤ v̄ and |θ̇| ≤ ω̄: :meth:`OmrModel.coriolis_bound`.
"""

from __future__ import annotations

import math

import numpy as np

from ccbook.errors import InvalidInput

__all__ = ["OmrModel", "TanhSteps", "OmrPerturbation", "OmrPlant", "AXES", "STATE_NAMES"]

#: The three decoupled subsystems (93), in plant-state order.
AXES = ("x", "y", "theta")
#: The plant state: one block z_j = (q_j, q̇_j, x_rj) of (94) per axis.
STATE_NAMES = ("x", "xdot", "xr_x", "y", "ydot", "xr_y", "theta", "thetadot", "xr_theta")
_TABLE_KEYS = ("m1", "m2", "r", "L", "ka", "kb", "kv", "Ra", "re", "I1", "I2", "I3", "Jm")


class OmrModel:
    """The matrices of (90)–(91) and the subsystems (93) from Table 1's parameters.

    Parameters
    ----------
    m1, m2, r, L, ka, kb, kv, Ra, re, I1, I2, I3, Jm : float
        Table 1 (SI units), all positive; :func:`ccbook.thesis.ch6.table1` gives the printed ones.

    Examples
    --------
    >>> from ccbook.thesis.ch6 import table1
    >>> model = OmrModel(**table1())
    >>> round(model.M1, 4), round(model.M3, 4)
    (4.4552, 0.1113)
    """

    def __init__(self, **table):
        missing = [k for k in _TABLE_KEYS if k not in table]
        extra = [k for k in table if k not in _TABLE_KEYS]
        if missing or extra:
            raise InvalidInput("table", sorted(table), f"needs exactly {', '.join(_TABLE_KEYS)}")
        for key in _TABLE_KEYS:
            value = table[key]
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise InvalidInput(key, value, "must be a positive finite number")
            setattr(self, key, float(value))
        r, L = self.r, self.L
        self.a1 = self.I2 + self.Jm * self.re**2
        self.a2 = 2.0 / r**2 * self.a1
        self.a3 = self.re**2 * (self.ka * self.kb / self.Ra + self.kv)
        self.M1 = self.M2 = self.m1 + 3 * self.m2 + 3 * self.a1 / (2 * r**2)
        self.M3 = 3 * self.m2 * L**2 + self.I1 + 3 * self.I3 + 3 * self.a1 * L**2 / r**2
        #: damping coefficients of (91a): q̈_j = −c_j q̇_j + …
        self.c_xy = 3 * self.a3 / (2 * r**2 * self.M1)
        self.c_theta = 3 * L**2 * self.a3 / (r**2 * self.M3)

    def E(self) -> np.ndarray:
        """The wheel matrix E of (90), shape (3, 3)."""
        s, L = math.sqrt(3.0) / 2.0, self.L
        return -1.0 / self.r * np.array([[s, -0.5, -L], [0.0, 1.0, -L], [-s, -0.5, -L]]).T

    def matrices(self, thetadot: float = 0.0) -> dict[str, np.ndarray]:
        """M, C(ξ̇) (with the coefficient a2 of (91a)), D and B of (90)."""
        E = self.E()
        Mr = np.diag([self.m1 + 3 * self.m2] * 2 + [3 * self.m2 * self.L**2 + self.I1 + 3 * self.I3])
        B = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
        return {
            "M": Mr + self.a1 * E @ E.T,
            "C": self.a2 * thetadot * B,
            "D": self.a3 * E @ E.T,
            "B": B,
        }

    def subsystem(self, axis: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A_j, B_j, C_z of (93) for ``axis`` in ``AXES`` (x and y are equal)."""
        if axis not in AXES:
            raise InvalidInput("axis", axis, "must be one of " + ", ".join(AXES))
        c, m = (self.c_theta, self.M3) if axis == "theta" else (self.c_xy, self.M1)
        return np.array([[0.0, 1.0], [0.0, -c]]), np.array([[0.0], [1.0 / m]]), np.array([[1.0, 0.0]])

    def coriolis_bound(self, v_bound: float, omega_bound: float) -> float:
        """Sup |a2 θ̇ q̇| for |q̇| ≤ v_bound, |θ̇| ≤ omega_bound: the Coriolis part of w̃ in (93), force units."""
        for name, value in (("v_bound", v_bound), ("omega_bound", omega_bound)):
            if not math.isfinite(value) or value < 0:
                raise InvalidInput(name, value, "must be a finite number ≥ 0")
        return self.a2 * v_bound * omega_bound


class TanhSteps:
    """r(t) = A[c + Σ_k s_k (1 + tanh(ωt − n_k ϕ))], the smooth step sequences of section 6.4.

    Parameters
    ----------
    amplitude : float
        A (the printed 0.3).
    omega, phi : float
        ω > 0 and ϕ ≥ 0 (printed 20 and 200): step k is centred at t_k = n_k ϕ/ω and lasts about 2/ω.
    steps : sequence of (sign, n)
        s_k = ±1 and the multiple n_k of ϕ; c = 1 as printed.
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
        self._base = self.amplitude * (1.0 + sum(s for s, _ in self.steps))
        self._terms = tuple((self.amplitude * s, c) for s, c in self._shifts)

    def __call__(self, t: float) -> float:
        """r(t) in plain floats."""
        wt, tanh = self.omega * t, math.tanh
        value = self._base
        for a, c in self._terms:
            value += a * tanh(wt - c)
        return value

    def values(self, t) -> np.ndarray:
        """R at the times ``t`` (vectorised)."""
        wt = self.omega * np.asarray(t, float)
        return self.amplitude * (1.0 + sum(s * (1.0 + np.tanh(wt - c)) for s, c in self._shifts))

    def switch_times(self) -> np.ndarray:
        """The step centres t_k = n_k ϕ/ω [s]."""
        return np.array([c / self.omega for _, c in self._shifts])

    def bound(self) -> float:
        """sup_t |r(t)|: the largest |A(1 + Σ_{k≤m} 2s_k)| over the plateaus m (steps well apart)."""
        level, out = 1.0, 1.0
        for s, _ in sorted(self.steps, key=lambda step: step[1]):
            level += 2 * s
            out = max(out, abs(level))
        return abs(self.amplitude) * out

    def peak_rate(self) -> float:
        """sup_t |ṙ(t)| = |A| ω (the slope of one tanh at its centre, steps well apart)."""
        return abs(self.amplitude) * self.omega


class OmrPerturbation:
    """w_j(t) = scale·(bias_j + amp_j sin(freq_j t + phase_j)), j = x, y, θ (section 6.4).

    Parameters
    ----------
    terms : sequence of three (bias, amplitude, frequency, phase)
    scale : float
        Multiplies all three (1 = as printed).
    """

    def __init__(self, terms, scale: float = 1.0):
        self.terms = tuple(tuple(float(v) for v in term) for term in terms)
        if len(self.terms) != 3 or any(len(term) != 4 for term in self.terms):
            raise InvalidInput("terms", terms, "needs three (bias, amplitude, frequency, phase)")
        if not math.isfinite(scale) or scale < 0:
            raise InvalidInput("scale", scale, "must be a finite number ≥ 0")
        self.scale = float(scale)
        self.q = 3

    def __call__(self, t: float, x: tuple) -> tuple:
        """(w1, w2, w3) at t (the disturbance protocol)."""
        (b1, a1, f1, p1), (b2, a2, f2, p2), (b3, a3, f3, p3) = self.terms
        k, sin = self.scale, math.sin
        return (
            k * (b1 + a1 * sin(f1 * t + p1)),
            k * (b2 + a2 * sin(f2 * t + p2)),
            k * (b3 + a3 * sin(f3 * t + p3)),
        )

    def bounds(self) -> np.ndarray:
        """sup_t |w_j| = scale·(|bias_j| + |amp_j|), shape (3,)."""
        return self.scale * np.array([abs(b) + abs(a) for b, a, _, _ in self.terms])


class OmrPlant:
    """The full OMR (91a) with the integral states of (94), as an engine plant (9 states, 3 inputs).

    State (x, ẋ, x_r1, y, ẏ, x_r2, θ, θ̇, x_r3) (``STATE_NAMES``), ẋ_rj = r_j(t) − q_j; the input
    τ is saturated per component, |σ(τ_j)| ≤ τ_max,j; w enters as in (90).

    Parameters
    ----------
    model : OmrModel
    references : three callables r_j(t)
    tau_max : three positive floats
    delta_I : float
        Parameter uncertainty of (93): the simulated damping is c_j(1 + δ_I), i.e. A_j + Δ_j with
        Δ_j = diag(0, 1) A_j δ_I.
    """

    n, p, q = 9, 3, 3

    def __init__(self, model: OmrModel, references, tau_max, *, delta_I: float = 0.0):
        self.model = model
        self.references = tuple(references)
        if len(self.references) != 3 or not all(callable(ref) for ref in self.references):
            raise InvalidInput("references", references, "needs three callables r_j(t)")
        lim = tuple(float(v) for v in tau_max)
        if len(lim) != 3 or not all(math.isfinite(v) and v > 0 for v in lim):
            raise InvalidInput("tau_max", tau_max, "needs three positive finite limits")
        if not math.isfinite(delta_I) or delta_I <= -1:
            raise InvalidInput("delta_I", delta_I, "must be > −1 (the damping must stay positive)")
        self.tau_max, self.delta_I = lim, float(delta_I)
        k = 1.0 + self.delta_I
        self._c = (-model.c_xy * k, -model.c_xy * k, -model.c_theta * k)
        self._g = (1.0 / model.M1, 1.0 / model.M2, 1.0 / model.M3)
        self._k = (model.a2 / model.M1, model.a2 / model.M2)

    def __call__(self, t: float, z: tuple, u: tuple, w: tuple) -> tuple:
        """The right-hand side of (91a) and of the integral states."""
        x, xd, _, y, yd, _, th, thd, _ = z
        m1, m2, m3 = self.tau_max
        s1 = m1 if u[0] > m1 else (-m1 if u[0] < -m1 else u[0])
        s2 = m2 if u[1] > m2 else (-m2 if u[1] < -m2 else u[1])
        s3 = m3 if u[2] > m3 else (-m3 if u[2] < -m3 else u[2])
        cx, cy, ct = self._c
        gx, gy, gt = self._g
        kx, ky = self._k
        rx, ry, rt = self.references
        return (
            xd,
            cx * xd - kx * thd * yd + gx * (s1 + w[0]),
            rx(t) - x,
            yd,
            cy * yd + ky * thd * xd + gy * (s2 + w[1]),
            ry(t) - y,
            thd,
            ct * thd + gt * (s3 + w[2]),
            rt(t) - th,
        )

    def matrix_rhs(self, z, u, w) -> np.ndarray:
        """ξ̈ = M⁻¹(σ(τ) + w − C(ξ̇)ξ̇ − (1 + δ_I)Dξ̇) from the matrices of (90), shape (3,) (for checks)."""
        z = np.asarray(z, float)
        xi_dot = z[[1, 4, 7]]
        mats = self.model.matrices(thetadot=float(xi_dot[2]))
        tau = np.clip(np.asarray(u, float), -np.array(self.tau_max), np.array(self.tau_max))
        force = tau + np.asarray(w, float) - mats["C"] @ xi_dot - (1 + self.delta_I) * mats["D"] @ xi_dot
        return np.linalg.solve(mats["M"], force)
