"""Ellipsoids and polytopes in the thesis's conventions (section 2.1 and (3)): the two set types.

``Ellipsoid(P, center)`` is ℰ(P, c) = {x : (x − c)ᵀ P (x − c) ≤ 1} with P ≻ 0
(:mod:`ccbook.core._ellipsoid`), and ``Polytope(b)`` is 𝒫 = {x : b x ≤ 1}, one face per row b_i
(:mod:`ccbook.core._polytope`). This module is the one import for both. Everything here is numpy and
scipy only: importing it loads neither matplotlib, cvxpy nor ipywidgets. Points are rows: a single
point has shape ``(n,)``, a batch ``(N, n)``.
"""

from ccbook.core._ellipsoid import Ellipsoid
from ccbook.core._polytope import Polytope

__all__ = ["Ellipsoid", "Polytope"]
