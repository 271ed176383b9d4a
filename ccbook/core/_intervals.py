"""Interval arithmetic of Lemma 1 and the Metzler property (sections 2.1–2.2).

Notation of section 2.1: A⁺ = max{0, A} and A⁻ = A⁺ − A (elementwise), so that A = A⁺ − A⁻ with
both parts non-negative. Interval predictors (chapter 4) are built on these bounds.
"""

from __future__ import annotations

import numpy as np

from ccbook._validation import as_array, as_square
from ccbook.errors import InvalidInput

__all__ = [
    "pos",
    "neg",
    "product_bounds",
    "interval_product_bounds",
    "is_metzler",
    "require_metzler",
]


def pos(A) -> np.ndarray:
    """A⁺ = max{0, A}, elementwise.

    Parameters
    ----------
    A : array_like
        Any shape.

    Returns
    -------
    ndarray
        A⁺, the shape of ``A``, entries ≥ 0.
    """
    return np.maximum(np.asarray(A, dtype=float), 0.0)


def neg(A) -> np.ndarray:
    """A⁻ = A⁺ − A = max{0, −A}, elementwise (non-negative).

    Parameters
    ----------
    A : array_like
        Any shape.

    Returns
    -------
    ndarray
        A⁻, the shape of ``A``, entries ≥ 0 (A = A⁺ − A⁻).
    """
    return np.maximum(-np.asarray(A, dtype=float), 0.0)


def _interval(name: str, lo, hi) -> tuple[np.ndarray, np.ndarray]:
    lo = as_array(f"{name}_lo", lo)
    hi = as_array(f"{name}_hi", hi)
    if lo.shape != hi.shape:
        raise InvalidInput(f"{name}_hi", hi, f"must have the shape of {name}_lo {lo.shape}")
    if np.any(lo > hi):
        raise InvalidInput(f"{name}_lo", lo, f"must be ≤ {name}_hi elementwise")
    return lo, hi


def product_bounds(A, x_lo, x_hi) -> tuple[np.ndarray, np.ndarray]:
    """Bounds (6) of Lemma 1 on A x for a constant A and x_lo ≤ x ≤ x_hi.

    Parameters
    ----------
    A : array_like, shape (m, n)
    x_lo, x_hi : array_like, shape (n,)

    Returns
    -------
    lower, upper : ndarray, shape (m,)
        A⁺x̲ − A⁻x̄ ≤ A x ≤ A⁺x̄ − A⁻x̲. Both are attained (the bounds are tight).
    """
    A = as_array("A", A, ndim=2)
    lo, hi = _interval("x", x_lo, x_hi)
    if lo.shape != (A.shape[1],):
        raise InvalidInput("x_lo", x_lo, f"must have shape ({A.shape[1]},)")
    Ap, An = pos(A), neg(A)
    return Ap @ lo - An @ hi, Ap @ hi - An @ lo


def interval_product_bounds(A_lo, A_hi, x_lo, *, x_hi) -> tuple[np.ndarray, np.ndarray]:
    """Bounds (7) of Lemma 1 on A x for A_lo ≤ A ≤ A_hi and x_lo ≤ x ≤ x_hi.

    Parameters
    ----------
    A_lo, A_hi : array_like, shape (m, n)
    x_lo, x_hi : array_like, shape (n,)

    Returns
    -------
    A_m, A_M : ndarray, shape (m,)
        A_m = A̲⁺x̲⁺ − Ā⁺x̲⁻ − A̲⁻x̄⁺ + Ā⁻x̄⁻ and A_M = Ā⁺x̄⁺ − A̲⁺x̄⁻ − Ā⁻x̲⁺ + A̲⁻x̲⁻.

    Notes
    -----
    Valid but not always tight: for a ∈ [−1, 2], x ∈ [−3, 1] the true range of a x is [−6, 3]
    and (7) gives [−7, 5].
    """
    Alo, Ahi = _interval("A", A_lo, A_hi)
    if Alo.ndim != 2:
        raise InvalidInput("A_lo", A_lo, "must be a matrix")
    lo, hi = _interval("x", x_lo, x_hi)
    if lo.shape != (Alo.shape[1],):
        raise InvalidInput("x_lo", x_lo, f"must have shape ({Alo.shape[1]},)")
    lower = pos(Alo) @ pos(lo) - pos(Ahi) @ neg(lo) - neg(Alo) @ pos(hi) + neg(Ahi) @ neg(hi)
    upper = pos(Ahi) @ pos(hi) - pos(Alo) @ neg(hi) - neg(Ahi) @ pos(lo) + neg(Alo) @ neg(lo)
    return lower, upper


def is_metzler(A, tol: float = 0.0) -> bool:
    """Whether every off-diagonal entry of the square matrix A is ≥ −tol (section 2.1)."""
    A = as_square("A", A)
    off = A[~np.eye(A.shape[0], dtype=bool)]
    return bool(np.all(off >= -tol))


def require_metzler(name: str, A, tol: float = 0.0) -> np.ndarray:
    """Return A, or raise ``InvalidInput`` naming the most negative off-diagonal entry.

    Parameters
    ----------
    name : str
        The argument's name, for the error message.
    A : array_like, shape (n, n)
        The matrix that must be Metzler (off-diagonal entries ≥ −tol).
    tol : float
        How negative an off-diagonal entry may be (rounding).

    Returns
    -------
    ndarray, shape (n, n)
        ``A`` as a float array.

    Raises
    ------
    InvalidInput
        If ``A`` is not square, or not Metzler.
    """
    A = as_square(name, A)
    if not is_metzler(A, tol):
        masked = np.where(np.eye(A.shape[0], dtype=bool), np.inf, A)
        i, j = np.unravel_index(np.argmin(masked), A.shape)
        raise InvalidInput(
            name, A, f"is not Metzler: entry ({i}, {j}) = {A[i, j]:.4g} is negative off the diagonal"
        )
    return A
