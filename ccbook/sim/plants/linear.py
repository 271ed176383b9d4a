"""The linear plant ẋ = Ax + Bσ(u) + Dw, and the controllability check every design needs."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.sim.kernels import KernelPlant, kernel
from ccbook.validation import as_bound, as_matrix, as_square, as_vector

__all__ = ["LinearPlant", "LinearModel", "linear_rhs", "require_controllable"]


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


@kernel
def linear_rhs(plant, t, x, u, w, dx):
    """ẋ = A x + B σ(u) + D w + c into ``dx``; σ clips u_j to ±u_max,j (∞ for an ideal actuator)."""
    A, B, D, lim, c = plant.A, plant.B, plant.D, plant.u_max, plant.c  # each field read once
    for i in range(A.shape[0]):
        acc = 0.0
        for j in range(A.shape[1]):
            acc += A[i, j] * x[j]
        for j in range(B.shape[1]):
            acc += B[i, j] * min(max(u[j], -lim[j]), lim[j])
        for j in range(D.shape[1]):
            acc += D[i, j] * w[j]
        dx[i] = acc + c[i]


class LinearModel(NamedTuple):
    """The numbers of :class:`LinearPlant`: A (n, n), B (n, p), D (n, q), u_max (p,), c (n,)."""

    A: np.ndarray
    B: np.ndarray
    D: np.ndarray
    u_max: np.ndarray
    c: np.ndarray
    rhs = linear_rhs


class LinearPlant(KernelPlant):
    """ẋ = A x + B σ(u) + D w + c, with an optional actuator limit σ of (9).

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, p)
    D : array_like, shape (n, q), optional
        Disturbance input (default: no disturbance, q = 0).
    u_max : float or array_like (p,), optional
        Actuator limit applied inside the plant; ``None`` for an ideal actuator.
    c : array_like, shape (n,), optional
        A constant input (default 0), e.g. F r of the extended system (12).
    """

    def __init__(self, A, B, D=None, *, u_max=None, c=None):
        self.A = as_square("A", A)
        n = self.A.shape[0]
        self.B = as_matrix("B", B, (n, None))
        self.D = np.zeros((n, 0)) if D is None else as_matrix("D", D, (n, None))
        self.n, self.p, self.q = n, self.B.shape[1], self.D.shape[1]
        if u_max is None:
            self.u_max = None
            limits = np.full(self.p, np.inf)
        else:
            self.u_max = tuple(float(v) for v in as_bound("u_max", u_max, self.p))
            limits = np.array(self.u_max)
        self.c = np.zeros(n) if c is None else as_vector("c", c, n)
        arrays = (self.A, self.B, self.D, limits, self.c)
        self.kernel = LinearModel(*(np.ascontiguousarray(M, dtype=float) for M in arrays))
