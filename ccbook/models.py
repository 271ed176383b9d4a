"""The plant catalogue: right-hand sides f(t, x, u, w) for the simulation engine.

A plant is a callable ``plant(t, x, u, w) -> dx`` on tuples of Python floats (see
:mod:`ccbook.controllers` for why floats), with attributes ``n`` (states), ``p`` (inputs) and
``q`` (disturbances). Chapter examples add their plants here; this module also holds the checks on
(A, B) pairs that every design needs.
"""

from __future__ import annotations

import numpy as np

from .affine import columns, compile_affine
from .errors import InvalidInput
from .validation import as_matrix, as_square

__all__ = ["LinearPlant", "require_controllable"]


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

    def __init__(self, A, B, D=None, u_max=None):
        self.A = as_square("A", A)
        n = self.A.shape[0]
        self.B = as_matrix("B", B, (n, None))
        self.D = np.zeros((n, 0)) if D is None else as_matrix("D", D, (n, None))
        self.n, self.p, self.q = n, self.B.shape[1], self.D.shape[1]
        if u_max is None:
            self.u_max = None
        else:
            lim = np.broadcast_to(np.asarray(u_max, dtype=float), (self.p,))
            if np.any(~np.isfinite(lim)) or np.any(lim <= 0):
                raise InvalidInput("u_max", u_max, "must be positive and finite")
            self.u_max = tuple(float(v) for v in lim)
        limits = None if self.u_max is None else {"u": self.u_max}
        cols = columns(("x", n), ("u", self.p), ("w", self.q), limits=limits)
        self._rhs = compile_affine(np.hstack([self.A, self.B, self.D]), cols, "t, x, u, w")

    def __call__(self, t: float, x: tuple, u: tuple, w: tuple) -> tuple:
        return self._rhs(t, x, u, w)


# --- Chapter 4: the nonlinear example of section 4.4 ---------------------------------------------


class IpExamplePlant:
    """The nonlinear system of section 4.4 (chapter 4).

        ẋ₁ = −x₁ + (1 + c12 x₁) x₂ + w,
        ẋ₂ = (c21 x₁ − 1) x₂ + u + w.

    The thesis prints c12 = 0.01, c21 = 0.2 and, as its polytopic description on |x_i| < 7,
    vertices with ±0.07 at (1, 2) and ±0.14 at (2, 1); the latter follow from c21 = 0.02, not 0.2
    (chapter 4's notebook shows both readings). A0 = [[−1, 1], [0, −1]], B = (0, 1)ᵀ, D = (1, 1)ᵀ.

    Parameters
    ----------
    c12, c21 : float
        Coefficients of the products x₁x₂ in ẋ₁ and ẋ₂.
    """

    n, p, q = 2, 1, 1
    A0 = np.array([[-1.0, 1.0], [0.0, -1.0]])
    B = np.array([[0.0], [1.0]])
    D = np.array([[1.0], [1.0]])

    def __init__(self, c12: float = 0.01, c21: float = 0.02):
        self.c12 = float(np.asarray(c12, dtype=float))
        self.c21 = float(np.asarray(c21, dtype=float))
        if not (np.isfinite(self.c12) and np.isfinite(self.c21)):
            raise InvalidInput("c21", (c12, c21), "coefficients must be finite")

    def __call__(self, t: float, x: tuple, u: tuple, w: tuple) -> tuple:
        x1, x2 = x
        return (-x1 + (1.0 + self.c12 * x1) * x2 + w[0], (self.c21 * x1 - 1.0) * x2 + u[0] + w[0])

    def field(self, x) -> np.ndarray:
        """The drift f(x) (u = w = 0) for x of shape (..., 2), vectorized."""
        x = np.asarray(x, dtype=float)
        x1, x2 = x[..., 0], x[..., 1]
        return np.stack([-x1 + (1.0 + self.c12 * x1) * x2, (self.c21 * x1 - 1.0) * x2], axis=-1)

    def scheduling(self, x_bar):
        """The factorization f(x) = (A0 + θ₁E₁₂ + θ₂E₂₁)x with θ₁ = c12 x₁, θ₂ = c21 x₂ on |x_i| ≤ x̄_i.

        Returns the two :class:`ccbook.lpv.Scheduling` terms for :func:`ccbook.lpv.polytopic_model`.
        """
        from .lpv import Scheduling, affine_range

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
