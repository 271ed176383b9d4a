"""Ellipsoids and polytopes in the thesis's conventions (section 2.1 and (3)).

``Ellipsoid(P, center)`` is ℰ(P, c) = {x : (x − c)ᵀ P (x − c) ≤ 1} with P ≻ 0, and
``Polytope(b)`` is 𝒫 = {x : b x ≤ 1}, one face per row b_i. Everything here is numpy and scipy
only: importing this module loads neither matplotlib, cvxpy nor ipywidgets. Points are rows:
a single point has shape ``(n,)``, a batch ``(N, n)``.
"""

from __future__ import annotations

from math import gamma, pi

import numpy as np
from scipy import optimize, spatial

from ccbook.errors import InvalidInput
from ccbook.validation import as_matrix, as_spd, as_vector

__all__ = ["Ellipsoid", "Polytope"]


def _points(name: str, x, n: int) -> tuple[np.ndarray, bool]:
    """Return ``x`` as an ``(N, n)`` array and whether a single point was given."""
    arr = np.asarray(x, dtype=float)
    single = arr.ndim == 1
    arr = np.atleast_2d(arr)
    if arr.ndim != 2 or arr.shape[1] != n:
        raise InvalidInput(name, x, f"must have shape ({n},) or (N, {n})")
    return arr, single


class Ellipsoid:
    """The ellipsoid ℰ(P, c) = {x : (x − c)ᵀ P (x − c) ≤ 1}.

    Parameters
    ----------
    P : array_like, shape (n, n)
        Symmetric positive-definite shape matrix.
    center : array_like, shape (n,), optional
        Centre c (default: the origin).

    Notes
    -----
    The projection onto a subset of coordinates (section 3.3) is the ellipsoid whose matrix is the
    Schur complement R_p = R11 − R12 R22⁻¹ R21, equal to ((R⁻¹)_11)⁻¹: project with the inverse's
    sub-block. The thesis's section 3.4 prints R11 − R21ᵀ R22 R21 (the inverse of R22 is missing).
    """

    def __init__(self, P, center=None):
        self.P = as_spd("P", P)
        n = self.P.shape[0]
        self.center = np.zeros(n) if center is None else as_vector("center", center, n)
        self.P.setflags(write=False)
        self.center.setflags(write=False)
        self._inv = np.linalg.inv(self.P)
        self._inv = 0.5 * (self._inv + self._inv.T)
        self._inv.setflags(write=False)

    def __repr__(self) -> str:
        return f"Ellipsoid(n={self.n}, volume={self.volume():.4g})"

    @property
    def n(self) -> int:
        """Dimension of the space."""
        return self.P.shape[0]

    @property
    def inverse(self) -> np.ndarray:
        """P⁻¹, shape (n, n): the ellipsoid's support matrix."""
        return self._inv

    def level(self, x) -> np.ndarray | float:
        """(x − c)ᵀ P (x − c) for a point ``(n,)`` (a float) or a batch ``(N, n)`` (shape (N,))."""
        pts, single = _points("x", x, self.n)
        d = pts - self.center
        val = np.einsum("ij,jk,ik->i", d, self.P, d)
        return float(val[0]) if single else val

    def contains(self, x, tol: float = 0.0) -> np.ndarray | bool:
        """Whether the point(s) satisfy (x − c)ᵀ P (x − c) ≤ 1 + tol."""
        val = self.level(x)
        return bool(val <= 1.0 + tol) if np.ndim(val) == 0 else val <= 1.0 + tol

    def support(self, d) -> np.ndarray | float:
        """Max over ℰ of dᵀx = dᵀc + (dᵀ P⁻¹ d)^½ for a direction ``(n,)`` or rows ``(k, n)``."""
        dirs, single = _points("d", d, self.n)
        val = dirs @ self.center + np.sqrt(np.einsum("ij,jk,ik->i", dirs, self._inv, dirs))
        return float(val[0]) if single else val

    def project(self, coords) -> Ellipsoid:
        """The projection onto the coordinates ``coords`` (a sequence of indices).

        The returned matrix is ((P⁻¹)[coords, coords])⁻¹, the Schur complement of the other block.
        """
        idx = np.asarray(coords, dtype=int).reshape(-1)
        if idx.size == 0 or np.any(idx < 0) or np.any(idx >= self.n) or len(set(idx)) != idx.size:
            raise InvalidInput("coords", coords, f"must be distinct indices in 0..{self.n - 1}")
        sub = self._inv[np.ix_(idx, idx)]
        return Ellipsoid(np.linalg.inv(sub), self.center[idx])

    def scaled(self, level: float) -> Ellipsoid:
        """The level set {x : (x − c)ᵀ P (x − c) ≤ level}."""
        if not level > 0:
            raise InvalidInput("level", level, "must be positive")
        return Ellipsoid(self.P / level, self.center)

    def volume(self) -> float:
        """Lebesgue volume: the unit-ball volume times det(P)^(−½)."""
        unit = pi ** (self.n / 2) / gamma(self.n / 2 + 1)
        _, logdet = np.linalg.slogdet(self.P)
        return float(unit * np.exp(-0.5 * logdet))

    def boundary(self, num: int = 200) -> np.ndarray:
        """``num`` points on the boundary of a 2-D ellipsoid, shape (num, 2), closed curve."""
        if self.n != 2:
            raise InvalidInput("ellipsoid", self.n, "boundary() needs a 2-D ellipsoid; project first")
        theta = np.linspace(0.0, 2.0 * pi, num)
        circle = np.column_stack([np.cos(theta), np.sin(theta)])
        return self.center + self._map_unit(circle)

    def surface(self, num: int = 40) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Grid ``(X, Y, Z)``, each of shape (num, num), on the surface of a 3-D ellipsoid."""
        if self.n != 3:
            raise InvalidInput("ellipsoid", self.n, "surface() needs a 3-D ellipsoid")
        u, v = np.meshgrid(np.linspace(0, 2 * pi, num), np.linspace(0, pi, num))
        sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
        pts = self.center + self._map_unit(sphere.reshape(-1, 3))
        X, Y, Z = (pts[:, i].reshape(num, num) for i in range(3))
        return X, Y, Z

    def sample_boundary(self, rng: np.random.Generator, num: int) -> np.ndarray:
        """``num`` random points on the boundary, shape (num, n), uniform in direction."""
        u = rng.standard_normal((num, self.n))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        return self.center + self._map_unit(u)

    def contains_ellipsoid(self, other: Ellipsoid, tol: float = 0.0) -> bool:
        """Exact test of ``other`` ⊂ ``self`` (with centres): max over other of the level ≤ 1 + tol."""
        return self.max_level_on(other) <= 1.0 + tol

    def max_level_on(self, other: Ellipsoid) -> float:
        """Max of (x − c)ᵀ P (x − c) over x in ``other``: a trust-region problem solved exactly.

        Notes
        -----
        Write other = {c₂ + L₂⁻ᵀ y : ‖y‖ ≤ 1} with P₂ = L₂L₂ᵀ and P = L Lᵀ. The level is ‖M y + d‖²
        with M = Lᵀ L₂⁻ᵀ, d = Lᵀ(c₂ − c). By the S-lemma its maximum over the unit ball is
        min over λ ≥ λ_max(H) of λ + dᵀd + gᵀ(λI − H)⁻¹g, with H = MᵀM and g = Mᵀd: a convex
        one-dimensional problem (written by hand: scipy has no trust-region maximiser).
        """
        if other.n != self.n:
            raise InvalidInput("other", other.n, f"must be an ellipsoid in dimension {self.n}")
        L = np.linalg.cholesky(self.P)
        M = L.T @ other._map_unit(np.eye(self.n)).T
        d = L.T @ (other.center - self.center)
        lam, Q = np.linalg.eigh(M.T @ M)
        g = Q.T @ (M.T @ d)
        top = lam[-1]
        near = lam >= top - 1e-12 * max(top, 1.0)
        g2 = g**2
        if np.sum(g2[near]) <= 1e-24 * max(float(d @ d), 1.0):
            rest = np.sum(g2[~near] / (top - lam[~near]) ** 2) if np.any(~near) else 0.0
            if rest <= 1.0:
                return float(top + d @ d + np.sum(g2[~near] / (top - lam[~near])))

        def slope(mu):
            return 1.0 - np.sum(g2 / (mu - lam) ** 2)

        # slope > 0 at hi (each term is at most g_i²/(2‖g‖)²) and → −∞ as mu → top⁺
        norm_g = float(np.sqrt(np.sum(g2)))
        hi = top + 2.0 * norm_g
        lo = top + norm_g
        while slope(lo) > 0:
            lo = top + 0.5 * (lo - top)
        mu = optimize.brentq(slope, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        return float(mu + d @ d + np.sum(g2 / (mu - lam)))

    def _map_unit(self, u: np.ndarray) -> np.ndarray:
        """Map rows ``u`` of the unit ball to the centred ellipsoid: x = L⁻ᵀu with P = L Lᵀ."""
        L = np.linalg.cholesky(self.P)
        return np.linalg.solve(L.T, u.T).T


class Polytope:
    """The polytope 𝒫 = {x : b x ≤ 1} of (3), with rows b_i (faces).

    Parameters
    ----------
    b : array_like, shape (k, n)
        Face normals scaled so that the faces are b_i x = 1. The origin is always inside. A zero row
        is allowed (the thesis uses it for an unconstrained integral state) and constrains nothing.
    """

    def __init__(self, b):
        self.b = as_matrix("b", b)
        if self.b.shape[0] == 0 or self.b.shape[1] == 0:
            raise InvalidInput("b", b, "an empty polytope description: b needs at least one face")
        self.b.setflags(write=False)
        self._bounded: bool | None = None

    @classmethod
    def box(cls, upper, lower=None) -> Polytope:
        """The box lower ≤ x ≤ upper (default lower = −upper); infinite bounds give no face."""
        hi = np.asarray(upper, dtype=float).reshape(-1)
        lo = -hi if lower is None else np.asarray(lower, dtype=float).reshape(-1)
        if hi.shape != lo.shape or np.any(np.isnan(hi)) or np.any(np.isnan(lo)):
            raise InvalidInput("upper", upper, "must be a vector matching lower, without NaN")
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
        """B x for a point ``(n,)`` (shape (k,)) or a batch ``(N, n)`` (shape (N, k))."""
        pts, single = _points("x", x, self.n)
        val = pts @ self.b.T
        return val[0] if single else val

    def max_constraint(self, x) -> np.ndarray | float:
        """max_i b_i x: at most 1 exactly when the point is inside."""
        val = np.max(np.atleast_2d(self.values(x)), axis=1)
        return float(val[0]) if np.ndim(x) == 1 else val

    def contains(self, x, tol: float = 0.0) -> np.ndarray | bool:
        """Whether the point(s) satisfy b x ≤ 1 + tol."""
        val = self.max_constraint(x)
        return bool(val <= 1.0 + tol) if np.ndim(val) == 0 else val <= 1.0 + tol

    def ellipsoid_margins(self, ellipsoid: Ellipsoid) -> np.ndarray:
        """Max over the ellipsoid of b_i x for each face: b_i c + (b_i P⁻¹ b_iᵀ)^½, shape (k,).

        With the centre at the origin, ``margins ** 2`` are the thesis's b_i R⁻¹ b_iᵀ.
        """
        if ellipsoid.n != self.n:
            raise InvalidInput("ellipsoid", ellipsoid.n, f"must have dimension {self.n}")
        return np.asarray(ellipsoid.support(self.b), dtype=float).reshape(-1)

    def contains_ellipsoid(self, ellipsoid: Ellipsoid, tol: float = 0.0) -> bool:
        """Exact test of ℰ ⊂ 𝒫: every face satisfies b_i c + (b_i P⁻¹ b_iᵀ)^½ ≤ 1 + tol."""
        return bool(np.all(self.ellipsoid_margins(ellipsoid) <= 1.0 + tol))

    def project(self, coords) -> Polytope:
        """The projection onto ``coords`` when every face involves only kept or only dropped coordinates.

        Faces on dropped coordinates alone vanish (the origin satisfies them, so they cut nothing
        from the projection). Faces that couple kept and dropped coordinates would need
        Fourier–Motzkin elimination, which is not implemented: they raise ``InvalidInput``.
        """
        idx = np.asarray(coords, dtype=int).reshape(-1)
        if idx.size == 0 or np.any(idx < 0) or np.any(idx >= self.n) or len(set(idx)) != idx.size:
            raise InvalidInput("coords", coords, f"must be distinct indices in 0..{self.n - 1}")
        other = np.setdiff1d(np.arange(self.n), idx)
        kept = np.any(self.b[:, idx] != 0, axis=1)
        dropped = np.any(self.b[:, other] != 0, axis=1) if other.size else np.zeros(self.k, bool)
        if np.any(kept & dropped):
            raise InvalidInput("coords", coords, "faces couple kept and dropped coordinates")
        if not np.any(kept):
            raise InvalidInput("coords", coords, "no face involves these coordinates")
        return Polytope(self.b[np.ix_(kept, idx)])

    def is_bounded(self) -> bool:
        """Whether 𝒫 is bounded (a linear programme per coordinate direction)."""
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
        """The vertices, shape (m, n); counter-clockwise in 2-D. The polytope must be bounded."""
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
        """Lebesgue volume of a bounded polytope."""
        verts = self.vertices()
        if self.n == 1:
            return float(verts[0, 0] - verts[1, 0])
        return float(spatial.ConvexHull(verts).volume)
