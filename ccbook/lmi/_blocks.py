"""Symmetric block algebra that works on numpy arrays and cvxpy expressions alike.

An LMI's builder is called twice: at compile time with cvxpy Variables and Parameters, and after the
solve with plain numpy arrays (the re-check). :func:`block`, :func:`he`, :func:`diag`,
:func:`diagonal` and :func:`logdet` return the same kind of value they are given.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import cvxpy as cp
import numpy as np

from ccbook.errors import CcbookError

__all__ = ["block", "he", "diag", "diagonal", "logdet"]


def _is_cvx(x: Any) -> bool:
    # numpy first: the re-check after every solve calls this on arrays, and cp.Expression is an ABC
    return not isinstance(x, (np.ndarray, float, int)) and isinstance(x, cp.Expression)


def he(M):
    """He{M} = M + Mᵀ (section 2.1), for numpy arrays or cvxpy expressions.

    Parameters
    ----------
    M : ndarray or cvxpy.Expression, shape (n, n)

    Returns
    -------
    ndarray or cvxpy.Expression, shape (n, n)
        M + Mᵀ, of the type of ``M``.
    """
    return M + M.T


def diag(x):
    """A diagonal matrix from a vector (numpy or cvxpy).

    Parameters
    ----------
    x : array_like or cvxpy.Expression, shape (n,)

    Returns
    -------
    ndarray or cvxpy.Expression, shape (n, n)
        diag(x), of the type of ``x``.
    """
    return cp.diag(x) if _is_cvx(x) else np.diag(np.asarray(x, dtype=float).reshape(-1))


def diagonal(M):
    """The diagonal of a square matrix as a vector (numpy or cvxpy)."""
    return cp.diag(M) if _is_cvx(M) else np.diag(np.asarray(M, dtype=float))


def logdet(X):
    """Log det X (numpy, via Cholesky; −inf if X is not positive definite) or cvxpy's log_det."""
    if _is_cvx(X):
        return cp.log_det(X)
    try:
        L = np.linalg.cholesky(np.asarray(X, dtype=float))
    except np.linalg.LinAlgError:
        return -np.inf
    return float(2.0 * np.sum(np.log(np.diag(L))))


def block(rows: Sequence[Sequence[Any]]):
    """Assemble a symmetric block matrix from its upper triangle.

    Parameters
    ----------
    rows : sequence of sequences
        Square grid of blocks; entries below the diagonal may be ``None`` (the ⋆ of the thesis) and
        are then filled with the transpose of the mirrored block. Scalars on the diagonal are
        promoted to 1 × 1 blocks.

    Returns
    -------
    numpy.ndarray or cvxpy.Expression
        The assembled matrix (cvxpy if any block is a cvxpy expression).
    """
    m = len(rows)
    grid = [[None] * m for _ in range(m)]
    for i in range(m):
        if len(rows[i]) != m:
            raise CcbookError(f"block(): row {i} has {len(rows[i])} blocks, expected {m}")
        for j in range(m):
            entry = rows[i][j]
            if entry is None:
                if j >= i:
                    raise CcbookError(f"block(): block ({i}, {j}) on or above the diagonal is None")
                entry = grid[j][i].T
            elif i == j and np.ndim(entry) == 0 and not _is_cvx(entry):
                entry = np.array([[float(entry)]])
            elif _is_cvx(entry) and entry.ndim < 2:
                entry = cp.reshape(entry, (1, 1), order="C")
            grid[i][j] = entry
    if any(_is_cvx(e) for row in grid for e in row):
        return cp.bmat(grid)
    return _assemble([[np.asarray(e, dtype=float) for e in row] for row in grid])


def _assemble(grid: list[list[np.ndarray]]) -> np.ndarray:
    """``np.block(grid)``: the same matrix, copied block by block when the blocks fit.

    The re-check of every solve assembles its LMIs here, and ``np.block`` spends most of its time on
    checking a nesting it must handle in general. A grid whose blocks are not matrices that fit their
    row and column goes to ``np.block`` itself, which also reports a misfit.
    """
    heights = [row[0].shape[0] if row[0].ndim == 2 else -1 for row in grid]
    widths = [entry.shape[1] if entry.ndim == 2 else -1 for entry in grid[0]]
    if any(entry.shape != (h, w) for row, h in zip(grid, heights) for entry, w in zip(row, widths)):
        return np.block(grid)
    out = np.empty((sum(heights), sum(widths)))
    top = 0
    for row, h in zip(grid, heights):
        left = 0
        for entry, w in zip(row, widths):
            out[top : top + h, left : left + w] = entry
            left += w
        top += h
    return out
