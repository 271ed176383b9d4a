"""Argument checks shared by every public constructor.

Each function converts its argument to a float array (or float), checks it, and raises
:class:`ccbook.errors.InvalidInput` naming the argument and the value when it is wrong. Nothing is
modified in place: the caller's arrays are copied.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any, ParamSpec, TypeVar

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
    "as_bound",
    "as_count",
    "as_name",
    "setting_keyword",
]

_SYMMETRY_RTOL = 1e-9
#: entries larger than this would overflow when two of them are multiplied (a square, b x, xᵀPx)
MAX_ENTRY = 1e150
#: smallest eigenvalue ÷ largest below which a positive-definite matrix is numerically singular
_CONDITION_RTOL = 1e-13


def as_array(name: str, value: Any, ndim: int | None = None, allow_inf: bool = False) -> np.ndarray:
    """Convert ``value`` to a finite real float array with ``ndim`` dimensions (a fresh copy).

    Complex values are refused (never cast silently), and so are entries above ``MAX_ENTRY`` in
    absolute value, whose products would overflow.
    """
    if value is None or isinstance(value, str | bytes):
        raise InvalidInput(name, value, "must be numeric, not " + ("None" if value is None else "text"))
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise InvalidInput(name, value, "must be numeric (an array of equal-length rows)") from None
    if np.iscomplexobj(raw):
        raise InvalidInput(name, value, "must be real, not complex")
    if raw.dtype.kind not in "biuf":
        if any(isinstance(x, complex | np.complexfloating) for x in raw.flat):
            raise InvalidInput(name, value, "must be real, not complex")
        try:
            raw = raw.astype(float)
        except (TypeError, ValueError):
            raise InvalidInput(name, value, "must be numeric") from None
    arr = np.array(raw, dtype=float)
    if ndim is not None and arr.ndim != ndim:
        raise InvalidInput(name, value, f"must have {ndim} dimension(s), has {arr.ndim}")
    if np.any(np.isnan(arr)) or (not allow_inf and not np.all(np.isfinite(arr))):
        raise InvalidInput(name, value, "contains NaN or infinity")
    finite = arr[np.isfinite(arr)]
    if finite.size and np.max(np.abs(finite)) > MAX_ENTRY:
        raise InvalidInput(name, value, f"entries must be at most {MAX_ENTRY:g} in absolute value")
    return arr


def as_vector(name: str, value: Any, size: int | None = None, allow_inf: bool = False) -> np.ndarray:
    """A finite 1-D float array of length ``size`` (a scalar is accepted when ``size == 1``).

    ``allow_inf`` admits ±inf (never NaN), e.g. for the unbounded sides of a box.
    """
    arr = as_array(name, value, allow_inf=allow_inf)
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
    if arr.shape[0] == 0:
        raise InvalidInput(name, value, "must be at least 1 x 1, is empty")
    return arr


def as_spd(name: str, value: Any, n: int | None = None) -> np.ndarray:
    """A symmetric positive-definite matrix (symmetrized copy).

    Raises
    ------
    InvalidInput
        If the matrix is not square, not symmetric to a relative tolerance of 1e-9, has an
        eigenvalue that is not positive, or is numerically singular (smallest eigenvalue below
        1e-13 times the largest, or an inverse that overflows).
    """
    arr = as_square(name, value, n)
    scale = max(np.max(np.abs(arr)), 1e-300)
    if np.max(np.abs(arr - arr.T)) > _SYMMETRY_RTOL * scale:
        raise InvalidInput(name, value, "must be symmetric")
    arr = 0.5 * (arr + arr.T)
    lam = np.linalg.eigvalsh(arr)
    lam_min, lam_max = float(lam[0]), float(lam[-1])
    if not lam_min > 0.0:
        raise InvalidInput(name, value, f"must be positive definite (smallest eigenvalue {lam_min:.3g})")
    if not (lam_min > _CONDITION_RTOL * lam_max and np.isfinite(1.0 / lam_min)):
        raise InvalidInput(
            name,
            value,
            f"must be well conditioned: eigenvalues {lam_min:.3g} … {lam_max:.3g} "
            f"(the smallest must exceed {_CONDITION_RTOL:g} × the largest, and its inverse be finite)",
        )
    return arr


def as_scalar(name: str, value: Any) -> float:
    """A finite float (a boolean is refused: ``True`` is not a number here)."""
    if isinstance(value, bool | np.bool_):
        raise InvalidInput(name, value, "must be a number, not a boolean")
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


def as_bound(name: str, value: Any, size: int, positive: bool = True) -> np.ndarray:
    """A bound per channel, shape (size,): a scalar is repeated; every entry finite (and > 0).

    Examples
    --------
    >>> as_bound("u_max", 2.0, 2)
    array([2., 2.])
    """
    arr = as_array(name, value)
    if arr.ndim == 0:
        arr = np.full(size, float(arr))
    if arr.shape != (size,):
        raise InvalidInput(
            name, value, f"must be a number or a vector of length {size}, has shape {arr.shape}"
        )
    if size == 0:
        raise InvalidInput(name, value, "must have at least one entry")
    if positive and not np.all(arr > 0):
        raise InvalidInput(name, value, "must be positive")
    return arr


def as_count(name: str, value: Any, low: int = 1, high: int | None = None) -> int:
    """An integer ``low ≤ value ≤ high`` (an int or numpy integer; not a float, bool or text).

    Examples
    --------
    >>> as_count("vertices", 4)
    4
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        raise InvalidInput(name, value, f"must be an integer ≥ {low} (an int, not {type(value).__name__})")
    count = int(value)
    if count < low or (high is not None and count > high):
        allowed = f"≥ {low}" if high is None else f"in {low} … {high}"
        raise InvalidInput(name, value, f"must be an integer {allowed}")
    return count


def as_name(name: str, value: Any, choices) -> str:
    """One of ``choices`` (text); ``InvalidInput`` listing them otherwise."""
    if not isinstance(value, str) or value not in choices:
        raise InvalidInput(name, value, "must be one of " + ", ".join(map(str, choices)))
    return value


_P = ParamSpec("_P")
_R = TypeVar("_R")


def setting_keyword(func: Callable[_P, _R]) -> Callable[_P, _R]:
    """``func`` also taking its keyword ``setting`` under the old name ``params`` (for one release).

    ``params=`` (a mapping of values) is passed on as ``setting=`` with a ``DeprecationWarning`` that
    names the new keyword; both given raise :class:`~ccbook.errors.InvalidInput`. ``params`` stays the
    name of a case's declarations (``Case.params``) and of the JSON reports' key.

    Parameters
    ----------
    func : callable
        A function with a keyword parameter ``setting``.

    Returns
    -------
    callable
        ``func`` with the alias (its signature, read by :func:`inspect.signature`, is ``func``'s).
    """

    @functools.wraps(func)
    def taking_params(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        if "params" in kwargs:
            value = kwargs.pop("params")
            if "setting" in kwargs:
                raise InvalidInput(
                    "params", value, "was given with setting: give setting only (params is its old name)"
                )
            warnings.warn(
                f"{func.__name__}(params=...) is deprecated: use setting=... (params names the declarations)",
                DeprecationWarning,
                stacklevel=2,
            )
            kwargs["setting"] = value
        return func(*args, **kwargs)

    return taking_params


def _shape_text(shape: tuple[int | None, int | None]) -> str:
    return "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
