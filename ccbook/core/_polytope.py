"""The polytope 𝒫 = {x : b x ≤ 1} of (3), one face per row b_i.

numpy and scipy only. Points are rows: a single point has shape ``(n,)``, a batch ``(N, n)``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy import optimize, spatial

from ccbook._validation import as_matrix, as_vector
from ccbook.core._points import as_indices, as_points, level_limit
from ccbook.errors import InvalidInput

if TYPE_CHECKING:
    from ccbook.core._ellipsoid import Ellipsoid

__all__ = ["Polytope"]


class Polytope:
    """The polytope 𝒫 = {x : b x ≤ 1} of (3), with rows b_i (faces).

    Parameters
    ----------
    b : array_like, shape (k, n)
        Face normals scaled so that the faces are b_i x = 1. The origin is always inside. A zero row
        is allowed (the thesis uses it for an unconstrained integral state) and constrains nothing.

    Examples
    --------
    >>> import numpy as np
    >>> from ccbook import Ellipsoid, Polytope
    >>> box = Polytope.box([2.0, 1.0])
    >>> box.k, box.contains([1.5, -0.5]), box.contains([0.0, 1.5])
    (4, True, False)
    >>> box.contains_ellipsoid(Ellipsoid(np.diag([1.0, 4.0]))), round(box.volume(), 6)
    (True, 8.0)
    """

    def __init__(self, b):
        self.b = as_matrix("b", b)
        if self.b.shape[0] == 0 or self.b.shape[1] == 0:
            raise InvalidInput("b", b, "an empty polytope description: b needs at least one face")
        self.b.setflags(write=False)
        self._bounded: bool | None = None

    @classmethod
    def box(cls, upper, lower=None) -> Polytope:
        """The box lower ≤ x ≤ upper (default lower = −upper); infinite bounds give no face.

        Parameters
        ----------
        upper : array_like, shape (n,)
            The upper bounds, positive (``inf``: no face).
        lower : array_like, shape (n,), optional
            The lower bounds, negative (default ``-upper``): the origin is inside, as {x : b x ≤ 1} needs.

        Returns
        -------
        Polytope
        """
        hi = as_vector("upper", upper, allow_inf=True)
        lo = -hi if lower is None else as_vector("lower", lower, hi.size, allow_inf=True)
        if np.any(hi <= 0) or np.any(lo >= 0):
            raise InvalidInput("upper", upper, "the box must contain the origin strictly (lower < 0 < upper)")
        eye = np.eye(hi.size)
        rows = [eye[i] / hi[i] for i in range(hi.size) if np.isfinite(hi[i])]
        rows += [eye[i] / lo[i] for i in range(hi.size) if np.isfinite(lo[i])]
        if not rows:
            raise InvalidInput("upper", upper, "every bound is infinite: no face left")
        return cls(np.array(rows))

    def __repr__(self) -> str:
        return f"Polytope(k={self.k}, n={self.n})"

    @property
    def n(self) -> int:
        """Dimension of the space."""
        return self.b.shape[1]

    @property
    def k(self) -> int:
        """Number of faces."""
        return self.b.shape[0]

    def values(self, x) -> np.ndarray:
        """B x for a point ``(n,)`` (shape (k,)) or a batch ``(N, n)`` (shape (N, k)).

        Parameters
        ----------
        x : array_like, shape (n,) or (N, n)

        Returns
        -------
        ndarray, shape (k,) or (N, k)
        """
        pts, single = as_points("x", x, self.n)
        val = pts @ self.b.T
        return val[0] if single else val

    def max_constraint(self, x) -> np.ndarray | float:
        """max_i b_i x: at most 1 exactly when the point is inside.

        Parameters
        ----------
        x : array_like, shape (n,) or (N, n)

        Returns
        -------
        float or ndarray, shape (N,)
        """
        val = np.max(np.atleast_2d(self.values(x)), axis=1)
        return float(val[0]) if np.ndim(x) == 1 else val

    def contains(self, x, tol: float = 0.0) -> np.ndarray | bool:
        """Whether the point(s) satisfy b x ≤ 1 + tol.

        Parameters
        ----------
        x : array_like, shape (n,) or (N, n)
        tol : float
            Slack on every face (rounding).

        Returns
        -------
        bool or ndarray of bool, shape (N,)
        """
        val, limit = self.max_constraint(x), level_limit(tol)
        return bool(val <= limit) if np.ndim(val) == 0 else val <= limit

    def ellipsoid_margins(self, ellipsoid: Ellipsoid) -> np.ndarray:
        """Max over the ellipsoid of b_i x for each face: b_i c + (b_i P⁻¹ b_iᵀ)^½, shape (k,).

        With the centre at the origin, ``margins ** 2`` are the thesis's b_i R⁻¹ b_iᵀ.

        Parameters
        ----------
        ellipsoid : Ellipsoid
            Of the polytope's dimension.

        Returns
        -------
        ndarray, shape (k,)
        """
        if not hasattr(ellipsoid, "support") or not isinstance(getattr(ellipsoid, "n", None), int):
            raise InvalidInput("ellipsoid", ellipsoid, "must be an Ellipsoid, e.g. Ellipsoid(P, center)")
        if ellipsoid.n != self.n:
            raise InvalidInput("ellipsoid", ellipsoid.n, f"must have dimension {self.n}")
        return np.asarray(ellipsoid.support(self.b), dtype=float).reshape(-1)

    def contains_ellipsoid(self, ellipsoid: Ellipsoid, tol: float = 0.0) -> bool:
        """Exact test of ℰ ⊂ 𝒫: every face satisfies b_i c + (b_i P⁻¹ b_iᵀ)^½ ≤ 1 + tol.

        Parameters
        ----------
        ellipsoid : Ellipsoid
            Of the polytope's dimension.
        tol : float
            Slack on every face (rounding).

        Returns
        -------
        bool
        """
        return bool(np.all(self.ellipsoid_margins(ellipsoid) <= level_limit(tol)))

    def project(self, coords) -> Polytope:
        """The projection onto ``coords`` when every face involves only kept or only dropped coordinates.

        Faces on dropped coordinates alone vanish (the origin satisfies them, so they cut nothing
        from the projection). Faces that couple kept and dropped coordinates would need
        Fourier–Motzkin elimination, which is not implemented: they raise ``InvalidInput``.

        Parameters
        ----------
        coords : sequence of int
            The kept coordinates.

        Returns
        -------
        Polytope
            In dimension ``len(coords)``.
        """
        idx = as_indices("coords", coords, self.n)
        other = np.setdiff1d(np.arange(self.n), idx)
        kept = np.any(self.b[:, idx] != 0, axis=1)
        dropped = np.any(self.b[:, other] != 0, axis=1) if other.size else np.zeros(self.k, bool)
        if np.any(kept & dropped):
            raise InvalidInput("coords", coords, "faces couple kept and dropped coordinates")
        if not np.any(kept):
            raise InvalidInput("coords", coords, "no face involves these coordinates")
        return Polytope(self.b[np.ix_(kept, idx)])

    def is_bounded(self) -> bool:
        """Whether 𝒫 is bounded (a linear programme per coordinate direction).

        Returns
        -------
        bool
        """
        if self._bounded is None:
            self._bounded = True
            for j in range(self.n):
                for sign in (1.0, -1.0):
                    c = np.zeros(self.n)
                    c[j] = -sign
                    res = optimize.linprog(c, A_ub=self.b, b_ub=np.ones(self.k), bounds=(None, None))
                    if res.status == 3:
                        self._bounded = False
                        return False
        return self._bounded

    def vertices(self) -> np.ndarray:
        """The vertices, shape (m, n); counter-clockwise in 2-D. The polytope must be bounded.

        Returns
        -------
        ndarray, shape (m, n)
        """
        if not self.is_bounded():
            raise InvalidInput("b", self.b, "the polytope is unbounded: it has no vertex list")
        rows = self.b[np.any(self.b != 0, axis=1)]
        if self.n == 1:
            return np.array([[1.0 / rows[rows > 0].min()], [1.0 / rows[rows < 0].max()]])
        halfspaces = np.hstack([rows, -np.ones((rows.shape[0], 1))])
        pts = spatial.HalfspaceIntersection(halfspaces, np.zeros(self.n)).intersections
        hull = spatial.ConvexHull(pts)
        verts = pts[hull.vertices]
        if self.n == 2:
            return verts
        return np.unique(np.round(verts, 12), axis=0)

    def volume(self) -> float:
        """Lebesgue volume of a bounded polytope.

        Returns
        -------
        float
        """
        verts = self.vertices()
        if self.n == 1:
            return float(verts[0, 0] - verts[1, 0])
        return float(spatial.ConvexHull(verts).volume)
