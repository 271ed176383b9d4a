"""Polytopic (LPV) descriptions of nonlinear systems: Assumptions 3 and 6.

Chapters 4 and 5 assume f(x) = (A0 + Σ_j α_j(x) A_j) x with Σ_j α_j = 1 and α_j ∈ (0, 1). The
convex polytopic method (thesis reference [51]) obtains such a description by writing the
nonlinearity as f(x) = (A0 + Σ_i θ_i(x) E_i) x, with scheduling functions θ_i bounded on the state
box, θ̲_i ≤ θ_i(x) ≤ θ̄_i. The 2^m corners of the parameter box then give the vertex matrices

    A_j = Σ_i θ_i^(j) E_i,   θ^(j) a corner of [θ̲, θ̄],

and the weights α_j(x) are the multilinear interpolation weights of θ(x) between the corners. The
factorization is a modelling choice (x1·x2 can be scheduled as (x1)·x2 in column 2 or as (x2)·x1
in column 1), so it is an argument here, never guessed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import product

import numpy as np

from ccbook._validation import as_square, as_vector
from ccbook.core._intervals import require_metzler
from ccbook.errors import InvalidInput

__all__ = ["Scheduling", "PolytopicModel", "polytopic_model", "affine_range"]


def affine_range(c, x_bar) -> tuple[float, float]:
    """The range of θ(x) = c·x over the box |x_i| ≤ x̄_i: ±Σ|c_i| x̄_i (exact)."""
    c = as_vector("c", c)
    x_bar = as_vector("x_bar", x_bar, c.size)
    half = float(np.abs(c) @ x_bar)
    return -half, half


@dataclass(frozen=True)
class Scheduling:
    """One scheduling term θ(x)·E of the factorization f(x) = (A0 + Σ θ_i(x) E_i) x.

    Attributes
    ----------
    name : str
        For display, e.g. ``"0.01 x1 at (1, 2)"``.
    E : ndarray, shape (n, n)
        Where θ enters.
    theta : callable
        ``theta(x)`` for x of shape (..., n) (vectorized).
    lower, upper : float
        Bounds of θ on the state box.
    """

    name: str
    E: np.ndarray
    theta: Callable[[np.ndarray], np.ndarray]
    lower: float
    upper: float


@dataclass(frozen=True)
class PolytopicModel:
    """f(x) = (A0 + Σ_j α_j(x) A_j) x on a state box, with the weights α_j(x).

    Attributes
    ----------
    A0 : ndarray, shape (n, n)
        Metzler (checked).
    vertices : ndarray, shape (N, n, n)
        The A_j of Assumption 3 / 6 (N = 2^m).
    terms : tuple of Scheduling
    """

    A0: np.ndarray
    vertices: np.ndarray
    terms: tuple[Scheduling, ...]

    @property
    def corners(self) -> np.ndarray:
        """The parameter-box corners θ^(j), shape (N, m), in the order of ``vertices``."""
        return np.array(list(product(*[(t.lower, t.upper) for t in self.terms])))

    def weights(self, x) -> np.ndarray:
        """α_j(x), shape (..., N): multilinear interpolation weights, summing to 1."""
        x = np.asarray(x, dtype=float)
        lam = []
        for t in self.terms:
            width = t.upper - t.lower
            lam.append(np.clip((np.asarray(t.theta(x)) - t.lower) / width, 0.0, 1.0))
        out = []
        for bits in product((0, 1), repeat=len(self.terms)):
            w = np.ones(x.shape[:-1])
            for b, l_i in zip(bits, lam):
                w = w * (l_i if b else 1.0 - l_i)
            out.append(w)
        return np.stack(out, axis=-1)

    def matrix(self, x) -> np.ndarray:
        """A0 + Σ_j α_j(x) A_j, shape (..., n, n)."""
        return self.A0 + np.einsum("...j,jkl->...kl", self.weights(x), self.vertices)

    def vertex_systems(self) -> np.ndarray:
        """A0 + A_j for every vertex, shape (N, n, n): one LMI per vertex covers every convex mix."""
        return self.A0 + self.vertices

    def a_max(self) -> float:
        """Max over convex weights of Σ_j α_j ‖A_j‖ = max_j ‖A_j‖ (chapter 5's A_max, as defined)."""
        return float(max(np.linalg.norm(Aj, 2) for Aj in self.vertices))


def polytopic_model(A0, terms: Sequence[Scheduling]) -> PolytopicModel:
    """Build the vertex matrices A_j from the scheduling terms (the convex polytopic method).

    Parameters
    ----------
    A0 : array_like, shape (n, n)
        The constant part of f(x) = (A0 + Σ θ_i(x) E_i) x; Metzler.
    terms : sequence of Scheduling
        The m scheduling terms θ_i(x) E_i with the bounds of θ_i on the state box.

    Returns
    -------
    PolytopicModel
        A0 and the N = 2^m vertex matrices A_j = Σ_i θ_i^(j) E_i, one per corner of the θ box.

    Raises
    ------
    InvalidInput
        If A0 is not Metzler, an E_i has the wrong shape, or a bound pair is empty or inverted.
    """
    A0 = require_metzler("A0", as_square("A0", A0))
    n = A0.shape[0]
    if not terms:
        raise InvalidInput("terms", terms, "needs at least one scheduling term")
    for t in terms:
        if np.shape(t.E) != (n, n):
            raise InvalidInput("E", t.E, f"of term {t.name!r} must have shape ({n}, {n})")
        if not (np.isfinite(t.lower) and np.isfinite(t.upper) and t.lower < t.upper):
            raise InvalidInput("bounds", (t.lower, t.upper), f"of term {t.name!r} must satisfy lower < upper")
    corners = list(product(*[(t.lower, t.upper) for t in terms]))
    vertices = np.array(
        [sum(c * np.asarray(t.E, float) for c, t in zip(corner, terms)) for corner in corners]
    )
    return PolytopicModel(A0, vertices, tuple(terms))
