"""The largest-volume ellipsoid inside a polytope (section 3.3, [31]).

It lives in the LMI layer, not beside :class:`ccbook.core.sets.Polytope`, because it
needs cvxpy, which :mod:`ccbook.core.sets` must not import.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._program import DEFAULT_TIGHTEN

__all__ = ["inscribed_ellipsoid"]


def inscribed_ellipsoid(polytope, centered: bool = True, solver: str = "CLARABEL"):
    """The largest-volume ellipsoid inside a bounded polytope {x : b x ≤ 1}.

    Parameters
    ----------
    polytope : ccbook.core.sets.Polytope
    centered : bool
        Centre fixed at the origin (the thesis's ℰ(R)): max log det X s.t. b_i X b_iᵀ ≤ 1, R = X⁻¹.
        Otherwise ℰ = {c + E u : ‖u‖ ≤ 1}: max log det E s.t. ‖E b_iᵀ‖ + b_i c ≤ 1, P = E⁻².
    solver : str
        The cvxpy solver.

    Returns
    -------
    ccbook.core.sets.Ellipsoid
        Checked after the solve with the exact containment test.
    """
    if not polytope.is_bounded():
        raise InvalidInput("polytope", polytope.b, "is unbounded: its largest ellipsoid is unbounded")
    n, b = polytope.n, polytope.b
    if centered:
        X = cp.Variable((n, n), symmetric=True)
        cons = [cp.sum(cp.multiply(b @ X, b), axis=1) <= 1 - DEFAULT_TIGHTEN]
        cp.Problem(cp.Maximize(cp.log_det(X)), cons).solve(solver=solver)
        if X.value is None:
            raise InfeasibleDesign("inscribed ellipsoid", "the solver returned no point")
        ell = Ellipsoid(np.linalg.inv(0.5 * (X.value + X.value.T)))
    else:
        E = cp.Variable((n, n), PSD=True)
        c = cp.Variable(n)
        cons = [cp.norm(E @ b[i], 2) + b[i] @ c <= 1 - DEFAULT_TIGHTEN for i in range(b.shape[0])]
        cp.Problem(cp.Maximize(cp.log_det(E)), cons).solve(solver=solver)
        if E.value is None:
            raise InfeasibleDesign("inscribed ellipsoid", "the solver returned no point")
        Einv = np.linalg.inv(0.5 * (E.value + E.value.T))
        ell = Ellipsoid(Einv @ Einv, c.value)
    if not polytope.contains_ellipsoid(ell):
        raise InfeasibleDesign("inscribed ellipsoid", "the returned ellipsoid leaves the polytope")
    return ell
