"""The linear plant ẋ = Ax + Bσ(u) + Dw, and the controllability check every design needs."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ccbook._validation import as_bound, as_matrix, as_square, as_vector
from ccbook.errors import InvalidInput, describe
from ccbook.sim._kernels import KernelPlant, kernel

__all__ = ["LinearPlant", "LinearModel", "linear_rhs", "require_controllable"]


#: relative tolerance of both controllability tests (of the largest singular value, of ‖[A B]‖₂)
CONTROLLABILITY_RTOL = 1e-9


def require_controllable(A, B, name: str = "(A, B)") -> None:
    """Raise ``InvalidInput`` unless (A, B) is controllable, by a rank test that scaling cannot fool.

    First rank[B, AB, …, Aⁿ⁻¹B] = n (python-control's ``ctrb``; SVD, relative tolerance 1e-9). The
    powers of A make that matrix ill-conditioned when A's eigenvalues spread (A = diag(1e6, −1e6)
    with a coupling is controllable, its ctrb has singular values 1e6 and 1e-6), so when it finds a
    rank below n the Popov–Belevitch–Hautus test decides: (A, B) is controllable iff
    rank[A − λI, B] = n at every eigenvalue λ of A, here σ_min[A − λI, B] > 1e-9 ‖[A B]‖₂. The error
    names the mode that B does not reach and that margin (its conditioning).
    """
    from control import ctrb  # imported here: python-control loads matplotlib

    A = as_square("A", A)
    B = as_matrix("B", B, (A.shape[0], None))
    n = A.shape[0]
    sv = np.linalg.svd(ctrb(A, B), compute_uv=False) if B.shape[1] else np.zeros(1)
    if int(np.sum(sv > CONTROLLABILITY_RTOL * max(sv[0], 1e-300))) == n:
        return
    AB = np.hstack([A, B])
    scale = max(float(np.linalg.norm(AB, 2)), 1e-300)
    margins = [
        (float(np.linalg.svd(np.hstack([A - lam * np.eye(n), B]), compute_uv=False)[-1]) / scale, lam)
        for lam in np.linalg.eigvals(A)
    ]
    margin, mode = min(margins, key=lambda m: m[0])
    if margin <= CONTROLLABILITY_RTOL:
        raise InvalidInput(
            name,
            AB,
            "is not controllable (to working precision): B does not reach the mode "
            f"λ = {describe(mode)} of A (PBH test: σ_min[A − λI, B] = {margin:.3g} ‖[A B]‖, "
            f"at most {CONTROLLABILITY_RTOL:g})",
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
