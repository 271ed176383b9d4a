"""The plant catalogue: right-hand sides f(t, x, u, w) for the simulation engine.

A plant is a callable ``plant(t, x, u, w) -> dx`` on tuples of Python floats (see
:mod:`ccbook.sim.controllers` for why floats), with attributes ``n`` (states), ``p`` (inputs) and
``q`` (disturbances). Chapter examples add their plants here; this module also holds the checks on
(A, B) pairs that every design needs.
"""

from __future__ import annotations

import math

import numpy as np

from ccbook.core.affine import columns, compile_affine
from ccbook.errors import InvalidInput
from ccbook.validation import as_bound, as_matrix, as_positive, as_scalar, as_square, as_vector

__all__ = [
    "LinearPlant",
    "Pendulum",
    "BilinearPlant",
    "IpExamplePlant",
    "EtExamplePlant",
    "et_example_lpv",
    "require_controllable",
]


def require_controllable(A, B, name: str = "(A, B)") -> None:
    """Raise ``InvalidInput`` unless rank[B, AB, …, Aⁿ⁻¹B] = n (python-control's ``ctrb``).

    The rank uses the SVD with a relative tolerance of 1e-9 of the largest singular value.
    """
    from control import ctrb  # imported here: python-control loads matplotlib

    A = as_square("A", A)
    B = as_matrix("B", B, (A.shape[0], None))
    C = ctrb(A, B)
    sv = np.linalg.svd(C, compute_uv=False)
    rank = int(np.sum(sv > 1e-9 * max(sv[0], 1e-300)))
    if rank < A.shape[0]:
        raise InvalidInput(
            name, np.hstack([A, B]), f"is not controllable: rank of ctrb is {rank} < n = {A.shape[0]}"
        )


class LinearPlant:
    """ẋ = A x + B σ(u) + D w, with an optional actuator limit σ of (9).

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, p)
    D : array_like, shape (n, q), optional
        Disturbance input (default: no disturbance, q = 0).
    u_max : float or array_like (p,), optional
        Actuator limit applied inside the plant; ``None`` for an ideal actuator.
    """

    def __init__(self, A, B, D=None, *, u_max=None):
        self.A = as_square("A", A)
        n = self.A.shape[0]
        self.B = as_matrix("B", B, (n, None))
        self.D = np.zeros((n, 0)) if D is None else as_matrix("D", D, (n, None))
        self.n, self.p, self.q = n, self.B.shape[1], self.D.shape[1]
        if u_max is None:
            self.u_max = None
        else:
            self.u_max = tuple(float(v) for v in as_bound("u_max", u_max, self.p))
        limits = None if self.u_max is None else {"u": self.u_max}
        cols = columns(("x", n), ("u", self.p), ("w", self.q), limits=limits)
        self._rhs = compile_affine(np.hstack([self.A, self.B, self.D]), cols, "t, x, u, w")

    def __call__(self, t: float, x: tuple, u: tuple, w: tuple) -> tuple:
        """The right-hand side f(t, x, u, w) of the plant."""
        return self._rhs(t, x, u, w)


# Chapter 3: the perturbed pendulum (26) with the integral state of (12).
class Pendulum:
    """The pendulum (26) with the integral state x_r of (12): z = (x1, x2, x_r).

    ẋ1 = x2 + d1 w,  ẋ2 = σ(u)/J − (mgl/(2J) + δ_p) sin x1 + d2 w,  ẋ_r = r − x1.

    Parameters
    ----------
    m, l, J, g : float
        Mass [kg], length [m], inertia [kg m²], gravity [m/s²] (section 3.4: 1, 0.707, 0.5, 9.815).
    delta_p : float
        The parameter uncertainty δ_p [1/s²] (10 % is 0.1734).
    r : float
        Reference for x1 [rad].
    u_max : float
        Actuator limit of σ.
    D : (float, float)
        Where w enters: (0, 1) as in (26b), matched; a non-zero first entry makes it unmatched.
    """

    n, p, q = 3, 1, 1

    def __init__(self, m=1.0, l=0.707, J=0.5, *, g=9.815, delta_p=0.1734, r=0.0, u_max=6.0, D=(0.0, 1.0)):  # noqa: E741
        self.m, self.l, self.J, self.g, self.u_max = (
            as_positive(name, value)
            for name, value in (("m", m), ("l", l), ("J", J), ("g", g), ("u_max", u_max))
        )
        self.delta_p, self.r = as_scalar("delta_p", delta_p), as_scalar("r", r)
        self.d1, self.d2 = (float(v) for v in as_vector("D", D, 2))
        self.c = self.m * self.g * self.l / (2.0 * self.J)

    def linearization(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A, B, C of section 3.4 (the linearization at the upright equilibrium, without δ_p)."""
        A = np.array([[0.0, 1.0], [-self.c, 0.0]])
        return A, np.array([[0.0], [1.0 / self.J]]), np.array([[1.0, 0.0]])

    def __call__(self, t: float, z: tuple, u: tuple, w: tuple) -> tuple:
        """The right-hand side f(t, x, u, w) of the plant."""
        x1, x2, _ = z
        m = self.u_max
        v = u[0]
        us = m if v > m else (-m if v < -m else v)
        return (
            x2 + self.d1 * w[0],
            us / self.J - (self.c + self.delta_p) * math.sin(x1) + self.d2 * w[0],
            self.r - x1,
        )


# Chapters 4 and 5: the nonlinear examples of sections 4.4 and 5.4.
class BilinearPlant:
    """ẋ₁ = −x₁ + (1 + c12 x₁) x₂ + w,  ẋ₂ = (c21 x₁ − 1) x₂ + u + w.

    The examples of section 4.4 (printed c12 = 0.01, c21 = 0.2) and section 5.4 (c12 = 1, c21 = 2).
    A0 = [[−1, 1], [0, −1]], B = (0, 1)ᵀ, D = (1, 1)ᵀ; n = 2, p = 1, q = 1. The input is applied as
    given (no actuator limit inside the plant), so a simulation shows whether a law respects u_max.

    Parameters
    ----------
    c12, c21 : float
        Coefficients of the products x₁x₂ in ẋ₁ and ẋ₂.
    """

    n, p, q = 2, 1, 1
    A0 = np.array([[-1.0, 1.0], [0.0, -1.0]])
    B = np.array([[0.0], [1.0]])
    D = np.array([[1.0], [1.0]])

    def __init__(self, c12: float, c21: float):
        self.c12 = as_scalar("c12", c12)
        self.c21 = as_scalar("c21", c21)

    def __call__(self, t: float, x: tuple, u: tuple, w: tuple) -> tuple:
        """The right-hand side f(t, x, u, w) of the plant."""
        x1, x2 = x
        return (-x1 + (1.0 + self.c12 * x1) * x2 + w[0], (self.c21 * x1 - 1.0) * x2 + u[0] + w[0])

    def field(self, x) -> np.ndarray:
        """The drift f(x) (u = w = 0) for x of shape (..., 2), vectorized."""
        x = np.asarray(x, dtype=float)
        x1, x2 = x[..., 0], x[..., 1]
        return np.stack([-x1 + (1.0 + self.c12 * x1) * x2, (self.c21 * x1 - 1.0) * x2], axis=-1)

    def scheduling(self, x_bar):
        """The factorization f(x) = (A0 + θ₁E₁₂ + θ₂E₂₁)x with θ₁ = c12 x₁, θ₂ = c21 x₂ on |x_i| ≤ x̄_i.

        Returns the two :class:`ccbook.core.lpv.Scheduling` terms for :func:`ccbook.core.lpv.polytopic_model`.
        """
        from ccbook.core.lpv import Scheduling, affine_range

        x_bar = np.asarray(x_bar, dtype=float)
        E12 = np.array([[0.0, 1.0], [0.0, 0.0]])
        E21 = np.array([[0.0, 0.0], [1.0, 0.0]])
        c12, c21 = self.c12, self.c21
        return [
            Scheduling(
                f"{c12:g} x1 at (1, 2)", E12, lambda x: c12 * x[..., 0], *affine_range([c12, 0.0], x_bar)
            ),
            Scheduling(
                f"{c21:g} x2 at (2, 1)", E21, lambda x: c21 * x[..., 1], *affine_range([0.0, c21], x_bar)
            ),
        ]


class IpExamplePlant(BilinearPlant):
    """Section 4.4 with c12 = 0.01 and, by default, c21 = 0.02.

    The thesis prints c21 = 0.2, but its printed vertices (±0.14 at (2, 1) on |x_i| < 7) follow from
    c21 = 0.02; chapter 4's notebook shows both readings and why the workbook uses 0.02.
    """

    def __init__(self, c12: float = 0.01, c21: float = 0.02):
        super().__init__(c12, c21)


class EtExamplePlant(BilinearPlant):
    """Section 5.4: c12 = 1, c21 = 2 (the printed A_j follow from this model on |x1| < 2, |x2| < 1)."""

    def __init__(self):
        super().__init__(1.0, 2.0)


def et_example_lpv(x_bar=(2.0, 1.0)):
    """The polytopic description f(x) = (A0 + Σ_j α_j(x) A_j) x of the section 5.4 plant on a box.

    Parameters
    ----------
    x_bar : array_like, shape (2,)
        Half-widths of the box |x_i| ≤ x̄_i on which the description holds (the thesis: (2, 1)).

    Returns
    -------
    ccbook.core.lpv.PolytopicModel
        Scheduling θ1 = x1 at entry (1, 2) and θ2 = 2 x2 at entry (2, 1): on the thesis's box the
        four vertices are the printed A_1 … A_4 (up to order).
    """
    from ccbook.core.lpv import polytopic_model
    from ccbook.validation import as_vector

    x_bar = as_vector("x_bar", x_bar, 2)
    if np.any(x_bar <= 0):
        raise InvalidInput("x_bar", x_bar, "must be positive half-widths")
    return polytopic_model(BilinearPlant.A0, EtExamplePlant().scheduling(x_bar))
