"""Affine maps on tuples of floats, compiled into a single Python expression.

The simulation engine calls the plant and the controller 10 000 times per 10 s run. A generic
row-by-row dot product costs about 1 µs per call for a 3-state plant; the same map written out as
one expression, skipping zero coefficients, costs about 0.1 µs. :func:`compile_affine` writes that
expression from the matrix, the way ``sympy.lambdify`` does: coefficients are inserted with
``repr(float)``, which round-trips exactly, so the compiled map equals the matrix product up to
the order of the floating-point additions.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["columns", "compile_affine"]


def columns(*blocks: tuple[str, int], limits: dict[str, Sequence[float]] | None = None) -> list[str]:
    """Column expressions for tuple arguments, e.g. ``columns(("x", 2), ("u", 1))``.

    ``limits={"u": u_max}`` replaces ``u[j]`` by its saturation σ_j(u_j) of (9).
    """
    out = []
    for name, size in blocks:
        lim = (limits or {}).get(name)
        for j in range(size):
            ref = f"{name}[{j}]"
            if lim is not None:
                ref = _clip(ref, float(lim[j]))
            out.append(ref)
    return out


def _clip(expr: str, limit: float) -> str:
    return f"_min(_max({expr}, {-limit!r}), {limit!r})"


def compile_affine(matrix, cols: Sequence[str], signature: str, *, limits=None):
    """Compile y = M·v, optionally clipped row by row, into a fast callable.

    Parameters
    ----------
    matrix : array_like, shape (m, len(cols))
        Finite coefficients.
    cols : sequence of str
        The expression each column multiplies, from :func:`columns`.
    signature : str
        The callable's argument list, e.g. ``"t, x, u, w"``; it must name every tuple used.
    limits : sequence of m floats, optional
        Clip row i to [−limits[i], limits[i]] (the saturation σ of (9)).

    Returns
    -------
    callable
        Returns a tuple of m floats.
    """
    M = np.asarray(matrix, dtype=float)
    if M.ndim != 2 or not np.all(np.isfinite(M)):
        raise ValueError("compile_affine needs a finite 2-D matrix")
    if len(cols) != M.shape[1]:
        raise ValueError(f"matrix has {M.shape[1]} columns, {len(cols)} column expressions given")
    rows = []
    for i in range(M.shape[0]):
        terms = [f"{float(c)!r}*{col}" for c, col in zip(M[i], cols) if c != 0.0]
        expr = " + ".join(terms) if terms else "0.0"
        rows.append(expr if limits is None else _clip(expr, float(limits[i])))
    body = ", ".join(rows) + ("," if len(rows) == 1 else "")
    return eval(f"lambda {signature}: ({body})", {"__builtins__": {}, "_min": min, "_max": max})  # noqa: S307
