"""A certificate that a set of LMIs has no solution: Clarabel's dual ray, checked with numpy.

A solver that stops without a solution proves nothing. For the conic form of the constraints,
``A x + s = b``, ``s ∈ 𝒦`` (cvxpy's Clarabel data: a zero cone, a nonnegative cone, second-order
cones, PSD cones in upper-triangular columnwise order with off-diagonals scaled by √2), a vector
``z ∈ 𝒦*`` with ``bᵀz < 0`` and ``Aᵀz = 0`` is a certificate (Farkas' lemma): any solution would give
``0 ≤ zᵀs = zᵀb − (Aᵀz)ᵀx < 0``.

Notes
-----
The ray Clarabel returns for a primal-infeasible problem is scaled to ``bᵀz = −1`` and then
*projected* onto 𝒦* with numpy (eigenvalues of each PSD block clipped at 0, nonnegative entries
clipped, each second-order block projected), so that z ∈ 𝒦* holds exactly. What remains inexact is
the residual r = Aᵀz ≠ 0. For any x with b − Ax ∈ 𝒦, ``0 ≤ zᵀ(b − Ax) = bᵀz − rᵀx`` gives
``‖x‖₂ ≥ −bᵀz / ‖r‖₂``: the certificate proves that **no solution exists with ‖x‖₂ below that radius**
(x the stacked vector of the program's variables, in the program's units). A radius many orders
above every bound the constraints impose on the variables is a proof for practical purposes; the
radius is reported, not hidden. The certificate concerns the constraints as compiled, i.e. with the
strict LMIs tightened by the program's margin (G ⪯ −margin·I).
"""

from __future__ import annotations

from typing import NamedTuple

import cvxpy as cp
import numpy as np
import scipy.sparse as sp

from ccbook.errors import CcbookError

__all__ = ["FarkasCertificate", "infeasibility_certificate"]


class FarkasCertificate(NamedTuple):
    """The checked certificate of :func:`infeasibility_certificate`.

    ``status`` of the feasibility solve, ``b_dot_z`` (< 0), ``residual`` ‖Aᵀz‖₂, ``radius`` =
    −bᵀz/‖Aᵀz‖₂ (no solution with ‖x‖₂ below it), ``size`` = len(x), ``proof``.
    """

    status: str
    b_dot_z: float
    residual: float
    radius: float
    size: int
    proof: bool


def _psd_project(v: np.ndarray, n: int) -> np.ndarray:
    """The svec v (upper triangle, columnwise, off-diagonals ×√2) of the PSD part of the matrix it packs."""
    iu = [(i, j) for j in range(n) for i in range(j + 1)]
    scale = np.array([1.0 if i == j else np.sqrt(2.0) for i, j in iu])
    M = np.zeros((n, n))
    for (i, j), val in zip(iu, v / scale, strict=True):
        M[i, j] = M[j, i] = val
    w, V = np.linalg.eigh(M)
    M = (V * np.clip(w, 0.0, None)) @ V.T
    return np.array([M[i, j] for i, j in iu]) * scale


def _soc_project(v: np.ndarray) -> np.ndarray:
    t, x = v[0], v[1:]
    nx = np.linalg.norm(x)
    if nx <= t:
        return v
    if nx <= -t:
        return np.zeros_like(v)
    a = 0.5 * (t + nx)
    return np.concatenate([[a], a * x / nx])


def _dual_cone_project(z: np.ndarray, dims) -> np.ndarray:
    """The vector z projected onto 𝒦* (the zero cone's dual is free; the others are self-dual)."""
    if dims.exp or dims.p3d or dims.pnd:
        raise CcbookError("the certificate check handles zero, nonnegative, second-order and PSD cones only")
    out, k = z.copy(), dims.zero
    out[k : k + dims.nonneg] = np.clip(z[k : k + dims.nonneg], 0.0, None)
    k += dims.nonneg
    for m in dims.soc:
        out[k : k + m] = _soc_project(z[k : k + m])
        k += m
    for n in dims.psd:
        m = n * (n + 1) // 2
        out[k : k + m] = _psd_project(z[k : k + m], n)
        k += m
    return out


def infeasibility_certificate(problem: cp.Problem, extra=(), *, min_radius: float = 1e6) -> FarkasCertificate:
    """Clarabel's certificate that ``problem``'s constraints have no solution, checked with numpy.

    The objective is dropped (a feasibility problem); the constraints keep their Parameter values.

    Parameters
    ----------
    problem : cvxpy.Problem
        Its constraints (Parameters set).
    extra : sequence of cvxpy constraints
        Constraints added to the problem's (e.g. a margin variable t ≥ 0).
    min_radius : float
        ``proof`` needs −bᵀz/‖Aᵀz‖₂ ≥ min_radius (module notes).

    Returns
    -------
    FarkasCertificate
        ``proof`` is False when Clarabel finds no certificate (or a solution) or its check fails.
    """
    import clarabel
    from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import dims_to_solver_cones

    feasibility = cp.Problem(cp.Minimize(0), [*problem.constraints, *extra])
    data, _, _ = feasibility.get_problem_data(cp.CLARABEL)
    A, b, dims = data["A"].tocsc(), np.asarray(data["b"], float), data["dims"]
    n = A.shape[1]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.max_iter = 200
    sol = clarabel.DefaultSolver(
        sp.csc_matrix((n, n)), np.zeros(n), A, b, dims_to_solver_cones(dims), settings
    ).solve()
    status = str(sol.status)
    z = np.asarray(sol.z, float)
    bz = float(b @ z)
    if not (np.all(np.isfinite(z)) and bz < 0):
        return FarkasCertificate(status, bz, float("nan"), 0.0, n, False)
    z = _dual_cone_project(z / -bz, dims)
    bz = float(b @ z)
    residual = float(np.linalg.norm(A.T @ z))
    radius = -bz / residual if residual > 0 else float("inf")
    return FarkasCertificate(status, bz, residual, radius, n, bool(bz < 0 and radius >= min_radius))
