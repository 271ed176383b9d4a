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
