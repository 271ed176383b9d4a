"""The three-wheeled omnidirectional mobile robot (OMR) of chapter 6: model (90)–(91) and its plant.

(90) is M ξ̈ + C(ξ̇) ξ̇ + D ξ̇ = σ(τ) + w with ξ = (x, y, θ). :class:`OmrModel` builds M, C, D, E
from Table 1's parameters and the subsystems (93); :class:`OmrPlant` is the full model (Coriolis
coupling included) with the integral states of (94), whose references r_j(t) are part of the plant
(ẋ_rj = r_j(t) − q_j, :class:`~ccbook.sim.plants._omr_signals.TanhSteps`). Its right-hand side is
one kernel, :func:`omr_rhs` (:mod:`ccbook.sim._kernels`): the compiled loops and the engine run it.

Notes
-----
With a1 = I2 + J_m r_e², a2 = (2/r²) a1, a3 = r_e²(k_a k_b/R_a + k_v) and the wheel matrix E of
(90), EEᵀ = diag(3/2, 3/2, 3L²)/r² (the three wheels sit at 120°), so M = M_r + a1 EEᵀ and
D = a3 EEᵀ are diagonal: M = diag(M1, M2, M3) with M1 = M2 = m1 + 3m2 + 3a1/(2r²) and
M3 = 3m2L² + I1 + 3I3 + 3a1L²/r², as printed under (91). (91a) is then

    ẍ = −(3a3/(2r²M1)) ẋ − (a2/M1) θ̇ ẏ + (σ(τ1) + w1)/M1,
    ÿ = −(3a3/(2r²M2)) ẏ + (a2/M2) θ̇ ẋ + (σ(τ2) + w2)/M2,
    θ̈ = −(3L²a3/(r²M3)) θ̇ + (σ(τ3) + w3)/M3.

**Two readings of the Coriolis coefficient.** The printed C(ξ̇) = (4/r²)(I2 + J_m r_e²) θ̇ B of (90)
has the coefficient 2·a2, twice the a2 that f of (91a) (and (93), built from it) uses. The reading is
explicit, :data:`CORIOLIS` (``"eq90"``: 2·a2, ``"eq91"``: a2); the plant and the design's bound follow
the same one (:meth:`OmrModel.coriolis_coefficient`). The default is ``"eq90"``, the larger: the text
does not settle which is right (the derivation is in [67], not reproduced), and a design whose
perturbation bound covers 2·a2 covers a2 too, while one built on a2 is not a proof for (90). (A
Newton–Euler derivation with E(θ) turning with the body gives a1·E Ė-type terms of coefficient
3a1/(2r²) = 0.75·a2, below both printed ones; a different frame convention gives another number, so
the workbook takes the larger printed coefficient rather than its own.) The printed a3 = r_e² t[…]
has a stray "t". The Coriolis terms ∓k θ̇ ẏ, ±k θ̇ ẋ (k the coefficient) are, in the input units of
(94), bounded by k v̄ ω̄ while |ẋ|, |ẏ| ≤ v̄ and |θ̇| ≤ ω̄: :meth:`OmrModel.coriolis_bound`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.sim._controllers import clip
from ccbook.sim._kernels import KernelPlant, kernel
from ccbook.sim.plants._omr_signals import TanhSteps, steps_value

__all__ = ["OmrModel", "OmrPlant", "OmrPlantModel", "omr_rhs", "AXES", "STATE_NAMES", "CORIOLIS"]

#: The three decoupled subsystems (93), in plant-state order.
AXES = ("x", "y", "theta")
#: The plant state: one block z_j = (q_j, q̇_j, x_rj) of (94) per axis.
STATE_NAMES = ("x", "xdot", "xr_x", "y", "ydot", "xr_y", "theta", "thetadot", "xr_theta")
#: The readings of the Coriolis coefficient: the equation followed → its multiple of a2 = (2/r²)a1.
CORIOLIS = {"eq90": 2.0, "eq91": 1.0}
_TABLE_KEYS = ("m1", "m2", "r", "L", "ka", "kb", "kv", "Ra", "re", "I1", "I2", "I3", "Jm")


class OmrModel:
    """The matrices of (90)–(91) and the subsystems (93) from Table 1's parameters.

    Parameters
    ----------
    **table : float
        Table 1's parameters by name, ``m1, m2, r, L, ka, kb, kv, Ra, re, I1, I2, I3, Jm`` (SI units),
        all positive; :func:`ccbook.thesis.ch6.table1` gives the printed ones.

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
        """The wheel matrix E of (90), shape (3, 3).

        Returns
        -------
        ndarray, shape (3, 3)
        """
        s, L = math.sqrt(3.0) / 2.0, self.L
        return -1.0 / self.r * np.array([[s, -0.5, -L], [0.0, 1.0, -L], [-s, -0.5, -L]]).T

    def coriolis_coefficient(self, reading: str = "eq90") -> float:
        """The Coriolis coefficient k of C(ξ̇) = k θ̇ B: 2·a2 as (90) prints it, a2 as (91a) uses it.

        Parameters
        ----------
        reading : {"eq90", "eq91"}
            The equation followed (:data:`CORIOLIS`).

        Returns
        -------
        float
            k [kg m²/… : N per (m/s · rad/s)].

        Raises
        ------
        InvalidInput
            For another reading.
        """
        if reading not in CORIOLIS:
            raise InvalidInput(
                "coriolis", reading, "must be 'eq90' (2·a2, as (90) prints) or 'eq91' (a2, (91a))"
            )
        return CORIOLIS[reading] * self.a2

    def matrices(self, thetadot: float = 0.0, coriolis: str = "eq90") -> dict[str, np.ndarray]:
        """M, C(ξ̇) (with the coefficient of the reading ``coriolis``), D and B of (90).

        Parameters
        ----------
        thetadot : float
            θ̇ [rad/s], on which C depends.
        coriolis : {"eq90", "eq91"}
            The reading of the Coriolis coefficient (:meth:`coriolis_coefficient`).

        Returns
        -------
        dict
            ``M``, ``C``, ``D``, ``B``, each shape (3, 3).
        """
        E = self.E()
        Mr = np.diag([self.m1 + 3 * self.m2] * 2 + [3 * self.m2 * self.L**2 + self.I1 + 3 * self.I3])
        B = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
        return {
            "M": Mr + self.a1 * E @ E.T,
            "C": self.coriolis_coefficient(coriolis) * thetadot * B,
            "D": self.a3 * E @ E.T,
            "B": B,
        }

    def subsystem(self, axis: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A_j, B_j, C_z of (93) for ``axis`` in ``AXES`` (x and y are equal).

        Parameters
        ----------
        axis : {"x", "y", "theta"}

        Returns
        -------
        (ndarray, ndarray, ndarray)
            A_j (2, 2), B_j (2, 1), C_z (1, 2).

        Raises
        ------
        InvalidInput
            For another axis.
        """
        if axis not in AXES:
            raise InvalidInput("axis", axis, "must be one of " + ", ".join(AXES))
        c, m = (self.c_theta, self.M3) if axis == "theta" else (self.c_xy, self.M1)
        return np.array([[0.0, 1.0], [0.0, -c]]), np.array([[0.0], [1.0 / m]]), np.array([[1.0, 0.0]])

    def coriolis_bound(self, v_bound: float, omega_bound: float, coriolis: str = "eq90") -> float:
        """Sup |k θ̇ q̇| for |q̇| ≤ v_bound, |θ̇| ≤ omega_bound: the Coriolis part of w̃ in (93), force units.

        Parameters
        ----------
        v_bound : float
            The bound of |q̇| [m/s].
        omega_bound : float
            The bound of |θ̇| [rad/s].
        coriolis : {"eq90", "eq91"}
            The reading of k (:meth:`coriolis_coefficient`): 2·a2 or a2.

        Returns
        -------
        float
        """
        for name, value in (("v_bound", v_bound), ("omega_bound", omega_bound)):
            if not math.isfinite(value) or value < 0:
                raise InvalidInput(name, value, "must be a finite number ≥ 0")
        return self.coriolis_coefficient(coriolis) * v_bound * omega_bound


@kernel
def omr_rhs(plant, t, x, u, w, dx):
    """ż of (91a) with the integral states of (94) into ``dx`` (module notes), z = ``x`` (9,).

    ẍ = c1 ẋ − k1 θ̇ ẏ + g1 (σ(τ1) + w1), ÿ = c2 ẏ + k2 θ̇ ẋ + g2 (σ(τ2) + w2),
    θ̈ = c3 θ̇ + g3 (σ(τ3) + w3), ẋ_rj = r_j(t) − q_j, with c_j = −(1 + δ_I) × the damping of (91a),
    g_j = 1/M_j, k_j = k/M_j (k the Coriolis coefficient of the plant's reading) and σ the saturation
    at τ_max,j.
    """
    xd, yd, thd = x[1], x[4], x[7]
    s1, s2, s3 = clip(u[0], plant.tau1), clip(u[1], plant.tau2), clip(u[2], plant.tau3)
    dx[0] = xd
    dx[1] = plant.c1 * xd - plant.k1 * thd * yd + plant.g1 * (s1 + w[0])
    dx[2] = steps_value(plant.r1, t) - x[0]
    dx[3] = yd
    dx[4] = plant.c2 * yd + plant.k2 * thd * xd + plant.g2 * (s2 + w[1])
    dx[5] = steps_value(plant.r2, t) - x[3]
    dx[6] = thd
    dx[7] = plant.c3 * thd + plant.g3 * (s3 + w[2])
    dx[8] = steps_value(plant.r3, t) - x[6]


class OmrPlantModel(NamedTuple):
    """The numbers of :class:`OmrPlant`: c_j, g_j, k_j and τ_max,j of :func:`omr_rhs`, r_1, r_2, r_3."""

    c1: float
    c2: float
    c3: float
    g1: float
    g2: float
    g3: float
    k1: float
    k2: float
    tau1: float
    tau2: float
    tau3: float
    r1: tuple
    r2: tuple
    r3: tuple
    rhs = omr_rhs


class OmrPlant(KernelPlant):
    """The full OMR (91a) with the integral states of (94), as an engine plant (9 states, 3 inputs).

    State (x, ẋ, x_r1, y, ẏ, x_r2, θ, θ̇, x_r3) (``STATE_NAMES``), ẋ_rj = r_j(t) − q_j; the input
    τ is saturated per component, |σ(τ_j)| ≤ τ_max,j; w enters as in (90).

    Parameters
    ----------
    model : OmrModel
    references : three TanhSteps
        r_1(t), r_2(t), r_3(t) (a constant reference is a :class:`TanhSteps` without steps).
    tau_max : three positive floats
    delta_I : float
        Parameter uncertainty of (93): the simulated damping is c_j(1 + δ_I), i.e. A_j + Δ_j with
        Δ_j = diag(0, 1) A_j δ_I.
    coriolis : {"eq90", "eq91"}
        The reading of the Coriolis coefficient (:meth:`OmrModel.coriolis_coefficient`): 2·a2 or a2.
    """

    n, p, q = 9, 3, 3

    def __init__(self, model: OmrModel, references, tau_max, *, delta_I: float = 0.0, coriolis: str = "eq90"):
        self.model = model
        self.references = tuple(references)
        if len(self.references) != 3 or not all(isinstance(ref, TanhSteps) for ref in self.references):
            raise InvalidInput("references", references, "needs three TanhSteps r_j(t)")
        lim = tuple(float(v) for v in tau_max)
        if len(lim) != 3 or not all(math.isfinite(v) and v > 0 for v in lim):
            raise InvalidInput("tau_max", tau_max, "needs three positive finite limits")
        if not math.isfinite(delta_I) or delta_I <= -1:
            raise InvalidInput("delta_I", delta_I, "must be > −1 (the damping must stay positive)")
        self.tau_max, self.delta_I = lim, float(delta_I)
        self.coriolis, coef = coriolis, model.coriolis_coefficient(coriolis)
        k = 1.0 + self.delta_I
        self.kernel = OmrPlantModel(
            -model.c_xy * k,
            -model.c_xy * k,
            -model.c_theta * k,
            1.0 / model.M1,
            1.0 / model.M2,
            1.0 / model.M3,
            coef / model.M1,
            coef / model.M2,
            *lim,
            *(ref.kernel for ref in self.references),
        )

    def matrix_rhs(self, z, u, w) -> np.ndarray:
        """ξ̈ = M⁻¹(σ(τ) + w − C(ξ̇)ξ̇ − (1 + δ_I)Dξ̇) from the matrices of (90), shape (3,) (for checks).

        Parameters
        ----------
        z : array_like, shape (9,)
            The plant's state (ξ̇ at indices 1, 4, 7).
        u : array_like, shape (3,)
            The torques τ before saturation.
        w : array_like, shape (3,)
            The perturbation.

        Returns
        -------
        ndarray, shape (3,)
            ξ̈.
        """
        z = np.asarray(z, float)
        xi_dot = z[[1, 4, 7]]
        mats = self.model.matrices(thetadot=float(xi_dot[2]), coriolis=self.coriolis)
        tau = np.clip(np.asarray(u, float), -np.array(self.tau_max), np.array(self.tau_max))
        force = tau + np.asarray(w, float) - mats["C"] @ xi_dot - (1 + self.delta_I) * mats["D"] @ xi_dot
        return np.linalg.solve(mats["M"], force)
