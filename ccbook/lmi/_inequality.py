"""A named matrix inequality and its numpy re-check at a point.

An LMI is written once, as a function ``build(v)`` of a mapping ``v`` from names to values: cvxpy
objects when :class:`ccbook.lmi._program.LmiProgram` compiles it, numpy arrays when :func:`recheck`
evaluates it at the returned point, so the re-check sees exactly the matrix the solver saw.

A strict inequality G ≺ 0 passes the re-check when λ_max(G) ≤ −margin/2, a non-strict one when
λ_max(G) ≤ 0 (an elementwise one: its largest entry); see :mod:`ccbook.lmi._program` for how they are
imposed.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ccbook.errors import CcbookError
from ccbook.lmi._record import Margin

__all__ = ["Lmi", "recheck", "DEFAULT_MARGIN"]

DEFAULT_MARGIN = 1e-6
_SYMMETRY_RTOL = 1e-9


@dataclass(frozen=True)
class Lmi:
    """A named matrix inequality F(v) ≺ 0 (or ⪯ 0, or elementwise ≤ 0).

    Parameters
    ----------
    name : str
        Name used in re-checks and error messages, e.g. ``"(23a)"`` or ``"decrease"``.
    build : callable
        ``build(v) -> F``; ``v`` maps names to cvxpy objects or numpy arrays.
    strict : bool
        F ≺ 0 (imposed with a margin) instead of F ⪯ 0.
    elementwise : bool
        F is a vector of scalar inequalities F_i ≤ 0 instead of a symmetric matrix.
    positive : bool
        The thesis writes the inequality as F ≻ 0 (or ⪰ 0); it is stored as −F ≺ 0.
    """

    name: str
    build: Callable[[Mapping[str, Any]], Any]
    strict: bool = True
    elementwise: bool = False
    positive: bool = False

    def normalized(self, values: Mapping[str, Any]):
        """The matrix G with the constraint read as G ≺ 0 (or ⪯ 0).

        Parameters
        ----------
        values : mapping
            A value for every variable and Parameter the LMI reads (numpy), or cvxpy objects.

        Returns
        -------
        ndarray or cvxpy.Expression
            G, symmetric.
        """
        F = self.build(values)
        return -F if self.positive else F


def recheck(
    lmis: Sequence[Lmi],
    values: Mapping[str, Any],
    margin: float = DEFAULT_MARGIN,
) -> dict[str, Margin]:
    """Evaluate each LMI at ``values`` with numpy and report its largest eigenvalue.

    Parameters
    ----------
    lmis : sequence of Lmi
    values : mapping
        Numpy values of every variable and parameter the builders use.
    margin : float
        The margin strict LMIs were imposed with; they pass when λ_max ≤ −margin/2.

    Returns
    -------
    dict
        name → :class:`Margin` (λ_max of the normalized matrix, the bound it must meet, pass/fail).
    """
    tops = _largest_eigenvalues(lmis, [np.asarray(lmi.normalized(values), dtype=float) for lmi in lmis])
    out = {}
    for lmi, top in zip(lmis, tops):
        bound = -0.5 * margin if lmi.strict else 0.0
        out[lmi.name] = Margin(lmi.name, top, bound, top <= bound, lmi.strict)
    return out


def _largest_eigenvalues(lmis: Sequence[Lmi], mats: Sequence[np.ndarray]) -> list[float]:
    """λ_max of each symmetric matrix (the largest entry of an elementwise constraint).

    The matrices of one size are checked and decomposed together (one ``eigvalsh`` call on their stack,
    which gives each matrix the eigenvalues of its own call); the first one, in the order of ``lmis``,
    that is not square or not symmetric (within 1e-9 of its largest entry) is an assembly error.
    """
    tops: list[float] = [0.0] * len(mats)
    square: dict[int, np.ndarray] = {}
    sizes: dict[int, list[int]] = {}
    bad = []
    for i, (lmi, G) in enumerate(zip(lmis, mats)):
        if lmi.elementwise:
            tops[i] = float(G.max())
            continue
        square[i] = G = np.atleast_2d(G)
        if G.ndim != 2 or G.shape[0] != G.shape[1]:
            bad.append(i)
        else:
            sizes.setdefault(G.shape[0], []).append(i)
    for members in sizes.values():
        S = np.stack([square[i] for i in members])
        scale = 1.0 + np.abs(S).max(axis=(1, 2))
        skew = np.abs(S - S.transpose(0, 2, 1)).max(axis=(1, 2))
        bad += [i for i, wrong in zip(members, skew > _SYMMETRY_RTOL * scale) if wrong]
        for i, top in zip(members, np.linalg.eigvalsh(0.5 * (S + S.transpose(0, 2, 1)))[:, -1]):
            tops[i] = float(top)
    if bad:
        raise CcbookError(f"LMI {lmis[min(bad)].name!r} is not symmetric: an assembly error")
    return tops
