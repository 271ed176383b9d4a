"""Argument checks shared by every public constructor.

Each function converts its argument to a float array (or float), checks it, and raises
:class:`ccbook.errors.InvalidInput` naming the argument and the value when it is wrong. Nothing is
modified in place: the caller's arrays are copied.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ccbook.errors import InvalidInput

__all__ = [
    "as_array",
    "as_vector",
    "as_matrix",
    "as_square",
    "as_spd",
    "as_scalar",
    "as_positive",
    "as_nonnegative",
]

_SYMMETRY_RTOL = 1e-9


def as_array(name: str, value: Any, ndim: int | None = None) -> np.ndarray:
    """Convert ``value`` to a finite float array with ``ndim`` dimensions (a fresh copy)."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInput(name, value, "must be numeric") from None
    if ndim is not None and arr.ndim != ndim:
        raise InvalidInput(name, value, f"must have {ndim} dimension(s), has {arr.ndim}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInput(name, value, "contains NaN or infinity")
    return arr


def as_vector(name: str, value: Any, size: int | None = None) -> np.ndarray:
    """A finite 1-D float array of length ``size`` (a scalar is accepted when ``size == 1``)."""
    arr = as_array(name, value)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1:
        raise InvalidInput(name, value, f"must be a vector, has shape {arr.shape}")
    if size is not None and arr.shape[0] != size:
        raise InvalidInput(name, value, f"must have length {size}, has length {arr.shape[0]}")
    return arr


def as_matrix(name: str, value: Any, shape: tuple[int | None, int | None] = (None, None)) -> np.ndarray:
    """A finite 2-D float array; ``None`` in ``shape`` leaves that dimension free."""
    arr = as_array(name, value, ndim=2)
    for axis, want in enumerate(shape):
        if want is not None and arr.shape[axis] != want:
            raise InvalidInput(name, value, f"must have shape {_shape_text(shape)}, has shape {arr.shape}")
    return arr


def as_square(name: str, value: Any, n: int | None = None) -> np.ndarray:
    """A finite square matrix, of size ``n`` when given."""
    arr = as_matrix(name, value, (n, n))
    if arr.shape[0] != arr.shape[1]:
        raise InvalidInput(name, value, f"must be square, has shape {arr.shape}")
    return arr


def as_spd(name: str, value: Any, n: int | None = None) -> np.ndarray:
    """A symmetric positive-definite matrix (symmetrized copy).

    Raises
    ------
    InvalidInput
        If the matrix is not square, not symmetric to a relative tolerance of 1e-9, or has an
        eigenvalue that is not positive.
    """
    arr = as_square(name, value, n)
    scale = max(np.max(np.abs(arr)), 1e-300)
    if np.max(np.abs(arr - arr.T)) > _SYMMETRY_RTOL * scale:
        raise InvalidInput(name, value, "must be symmetric")
    arr = 0.5 * (arr + arr.T)
    lam_min = float(np.linalg.eigvalsh(arr)[0])
    if not lam_min > 0.0:
        raise InvalidInput(name, value, f"must be positive definite (smallest eigenvalue {lam_min:.3g})")
    return arr


def as_scalar(name: str, value: Any) -> float:
    """A finite float."""
    arr = as_array(name, value)
    if arr.size != 1:
        raise InvalidInput(name, value, f"must be a scalar, has shape {arr.shape}")
    return float(arr.reshape(()))


def as_positive(name: str, value: Any) -> float:
    """A finite float > 0."""
    x = as_scalar(name, value)
    if not x > 0.0:
        raise InvalidInput(name, value, "must be positive")
    return x


def as_nonnegative(name: str, value: Any) -> float:
    """A finite float >= 0."""
    x = as_scalar(name, value)
    if not x >= 0.0:
        raise InvalidInput(name, value, "must be non-negative")
    return x


def _shape_text(shape: tuple[int | None, int | None]) -> str:
    return "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
