"""Points as rows: a single point has shape ``(n,)``, a batch ``(N, n)`` (the convention of the sets)."""

from __future__ import annotations

import numpy as np

from ccbook._validation import as_scalar
from ccbook.errors import InvalidInput

__all__ = ["as_points", "as_indices", "level_limit"]


def as_points(name: str, x, n: int) -> tuple[np.ndarray, bool]:
    """Return ``x`` as an ``(N, n)`` array and whether a single point was given.

    Text, complex and other non-numeric values are refused (``InvalidInput`` naming ``name``); NaN and
    ±inf pass, so that a diverged trajectory still has a level.
    """
    if isinstance(x, str | bytes):
        raise InvalidInput(name, x, "must be numeric, not text")
    try:
        raw = np.asarray(x)
        arr = None if np.iscomplexobj(raw) else np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInput(name, x, f"must be numeric, of shape ({n},) or (N, {n})") from None
    if arr is None:
        raise InvalidInput(name, x, "must be real, not complex")
    single = arr.ndim == 1
    arr = np.atleast_2d(arr)
    if arr.ndim != 2 or arr.shape[1] != n:
        raise InvalidInput(name, x, f"must have shape ({n},) or (N, {n})")
    return arr, single


def level_limit(tol) -> float:
    """``1 + tol``, the level a point of a set may reach, for a finite real ``tol``.

    A finite float passes at once (``contains`` is on hot paths); anything else is read by
    :func:`~ccbook._validation.as_scalar`, so text, None, a boolean, NaN or ±inf raise ``InvalidInput``
    naming ``tol`` and the value.

    Examples
    --------
    >>> level_limit(1e-9) > 1.0, level_limit(0)
    (True, 1.0)
    """
    if type(tol) is float and tol - tol == 0.0:  # finite (NaN and ±inf give NaN)
        return 1.0 + tol
    return 1.0 + as_scalar("tol", tol)


def as_indices(name: str, coords, n: int) -> np.ndarray:
    """``coords`` as distinct integer indices in 0..n−1, shape (k,), k ≥ 1 (never a float truncated).

    Examples
    --------
    >>> as_indices("coords", [1, 0], 3).tolist()
    [1, 0]
    """
    raw = np.asarray([coords] if isinstance(coords, str | bytes) else coords)
    idx = raw.reshape(-1)
    if (
        raw.dtype.kind not in "iu"  # 0.7, True, "a": refused, not cast to an index
        or idx.size == 0
        or np.any(idx < 0)
        or np.any(idx >= n)
        or len(set(idx.tolist())) != idx.size
    ):
        raise InvalidInput(name, coords, f"must be distinct integer indices in 0..{n - 1}")
    return idx
