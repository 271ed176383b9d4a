"""The ellipsoid ℰ(P, c) = {x : (x − c)ᵀ P (x − c) ≤ 1} with P ≻ 0 (section 2.1).

numpy and scipy only. Points are rows: a single point has shape ``(n,)``, a batch ``(N, n)``.
"""

from __future__ import annotations

from math import gamma, pi

import numpy as np
from scipy import optimize

from ccbook._validation import as_count, as_positive, as_spd, as_vector
from ccbook.core._points import as_indices, as_points, level_limit
from ccbook.errors import InvalidInput
from ccbook.limits import MAX_POINTS

__all__ = ["Ellipsoid"]

#: halvings of lo − top before it is below the float spacing of any double
_MAX_HALVINGS = 1100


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

    Examples
    --------
    >>> import numpy as np
    >>> from ccbook import Ellipsoid
    >>> E = Ellipsoid(np.diag([1.0, 4.0]))
    >>> E.contains([0.9, 0.0]), E.contains([0.0, 0.6])
    (True, False)
    >>> round(E.volume(), 4), E.project([1]).P.tolist()
    (1.5708, [[4.0]])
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
        """(x − c)ᵀ P (x − c) for a point ``(n,)`` (a float) or a batch ``(N, n)`` (shape (N,)).

        Parameters
        ----------
        x : array_like, shape (n,) or (N, n)

        Returns
        -------
        float or ndarray, shape (N,)
        """
        pts, single = as_points("x", x, self.n)
        d = pts - self.center
        val = np.einsum("ij,jk,ik->i", d, self.P, d)
        return float(val[0]) if single else val

    def contains(self, x, tol: float = 0.0) -> np.ndarray | bool:
        """Whether the point(s) satisfy (x − c)ᵀ P (x − c) ≤ 1 + tol.

        Parameters
        ----------
        x : array_like, shape (n,) or (N, n)
        tol : float
            Slack on the level (rounding).

        Returns
        -------
        bool or ndarray of bool, shape (N,)
        """
        val, limit = self.level(x), level_limit(tol)
        return bool(val <= limit) if np.ndim(val) == 0 else val <= limit

    def support(self, d) -> np.ndarray | float:
        """Max over ℰ of dᵀx = dᵀc + (dᵀ P⁻¹ d)^½ for a direction ``(n,)`` or rows ``(k, n)``.

        Parameters
        ----------
        d : array_like, shape (n,) or (k, n)

        Returns
        -------
        float or ndarray, shape (k,)
            h_ℰ(d).
        """
        dirs, single = as_points("d", d, self.n)
        val = dirs @ self.center + np.sqrt(np.einsum("ij,jk,ik->i", dirs, self._inv, dirs))
        return float(val[0]) if single else val

    def project(self, coords) -> Ellipsoid:
        """The projection onto the coordinates ``coords`` (a sequence of indices).

        The returned matrix is ((P⁻¹)[coords, coords])⁻¹, the Schur complement of the other block.

        Parameters
        ----------
        coords : sequence of int
            The kept coordinates, in the order wanted.

        Returns
        -------
        Ellipsoid
            In dimension ``len(coords)``.
        """
        idx = as_indices("coords", coords, self.n)
        sub = self._inv[np.ix_(idx, idx)]
        return Ellipsoid(np.linalg.inv(sub), self.center[idx])

    def scaled(self, level: float) -> Ellipsoid:
        """The level set {x : (x − c)ᵀ P (x − c) ≤ level}.

        Parameters
        ----------
        level : float
            Positive.

        Returns
        -------
        Ellipsoid
            P / level, the same centre.
        """
        level = as_positive("level", level)
        try:
            with np.errstate(over="ignore"):  # an overflow is refused below, naming level
                scaled = self.P / level
            return Ellipsoid(scaled, self.center)
        except InvalidInput:
            raise InvalidInput(
                "level", level, f"must keep P / level finite and positive definite (P of {self!r})"
            ) from None

    def volume(self) -> float:
        """Lebesgue volume: the unit-ball volume times det(P)^(−½).

        Returns
        -------
        float
        """
        unit = pi ** (self.n / 2) / gamma(self.n / 2 + 1)
        _, logdet = np.linalg.slogdet(self.P)
        return float(unit * np.exp(-0.5 * logdet))

    def boundary(self, num: int = 200) -> np.ndarray:
        """``num`` points on the boundary of a 2-D ellipsoid, shape (num, 2), closed curve.

        Parameters
        ----------
        num : int
            The number of points (the first is repeated at the end).

        Returns
        -------
        ndarray, shape (num, 2)
        """
        if self.n != 2:
            raise InvalidInput("ellipsoid", self.n, "boundary() needs a 2-D ellipsoid; project first")
        theta = np.linspace(0.0, 2.0 * pi, as_count("num", num, 1, MAX_POINTS))
        circle = np.column_stack([np.cos(theta), np.sin(theta)])
        return self.center + self._map_unit(circle)

    def surface(self, num: int = 40) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Grid ``(X, Y, Z)``, each of shape (num, num), on the surface of a 3-D ellipsoid.

        Parameters
        ----------
        num : int
            Points per grid direction.

        Returns
        -------
        (ndarray, ndarray, ndarray)
            X, Y, Z of shape (num, num), for ``plot_surface``.
        """
        if self.n != 3:
            raise InvalidInput("ellipsoid", self.n, "surface() needs a 3-D ellipsoid")
        num = as_count("num", num, 2, 2000)
        u, v = np.meshgrid(np.linspace(0, 2 * pi, num), np.linspace(0, pi, num))
        sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
        pts = self.center + self._map_unit(sphere.reshape(-1, 3))
        X, Y, Z = (pts[:, i].reshape(num, num) for i in range(3))
        return X, Y, Z

    def sample_boundary(self, rng: np.random.Generator, num: int) -> np.ndarray:
        """``num`` random points on the boundary, shape (num, n), uniform in direction.

        Parameters
        ----------
        rng : numpy.random.Generator
            The source of randomness (seeded by the caller).
        num : int
            The number of points.

        Returns
        -------
        ndarray, shape (num, n)
        """
        u = rng.standard_normal((as_count("num", num, 1, MAX_POINTS), self.n))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        return self.center + self._map_unit(u)

    def contains_ellipsoid(self, other: Ellipsoid, tol: float = 0.0) -> bool:
        """Exact test of ``other`` ⊂ ``self`` (with centres): max over other of the level ≤ 1 + tol.

        Parameters
        ----------
        other : Ellipsoid
            Of the same dimension.
        tol : float
            Slack on the level (rounding).

        Returns
        -------
        bool
        """
        return self.max_level_on(other) <= level_limit(tol)

    def max_level_on(self, other: Ellipsoid) -> float:
        """Max of (x − c)ᵀ P (x − c) over x in ``other``: a trust-region problem solved exactly.

        Parameters
        ----------
        other : Ellipsoid
            Of the same dimension.

        Returns
        -------
        float
            At most 1 exactly when ``other`` ⊂ ``self``.

        Notes
        -----
        Write other = {c₂ + L₂⁻ᵀ y : ‖y‖ ≤ 1} with P₂ = L₂L₂ᵀ and P = L Lᵀ. The level is ‖M y + d‖²
        with M = Lᵀ L₂⁻ᵀ, d = Lᵀ(c₂ − c). By the S-lemma its maximum over the unit ball is
        min over λ ≥ λ_max(H) of λ + dᵀd + gᵀ(λI − H)⁻¹g, with H = MᵀM and g = Mᵀd: a convex
        one-dimensional problem (written by hand: scipy has no trust-region maximiser).
        """
        if not isinstance(other, Ellipsoid):
            raise InvalidInput("other", other, "must be an Ellipsoid (make one with Ellipsoid(P, center))")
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
        for _ in range(_MAX_HALVINGS):  # lo − top halves each time: it reaches float spacing first
            if not slope(lo) > 0:
                break
            lo = top + 0.5 * (lo - top)
        mu = optimize.brentq(slope, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        return float(mu + d @ d + np.sum(g2 / (mu - lam)))

    def _map_unit(self, u: np.ndarray) -> np.ndarray:
        """Map rows ``u`` of the unit ball to the centred ellipsoid: x = L⁻ᵀu with P = L Lᵀ."""
        L = np.linalg.cholesky(self.P)
        return np.linalg.solve(L.T, u.T).T
