"""LMI forms of the set conditions every design needs, in terms of X = R⁻¹.

- ℰ(R) ⊂ 𝒫 = {b z ≤ 1}:  b_i X b_iᵀ ≤ 1 for every face (section 3.3, (23c), (70e), (114c)); for a
  face b_i = ±e_k/c_i this is X_kk/c_i² ≤ 1, with 1/c_i² a Parameter (``inside_box``).
- ℰ(R) ⊂ {|G0_j z| ≤ u_j}:  [X, Z_jᵀ; Z_j, u_j²] ⪰ 0 with Z = G0 X (Schur complement of
  G0_j X G0_jᵀ ≤ u_j²; (23b), (70b), (114b)): where Lemma 3's sector condition applies.
- z0 ∈ ℰ(R):  [1, z0ᵀ; z0, X] ⪰ 0 (Schur complement of z0ᵀ X⁻¹ z0 ≤ 1).
- the ball {‖z − z0‖ ≤ ε} ⊂ ℰ(R):  [X, z0, εI; ⋆, 1 − λ, 0; ⋆, ⋆, λI] ⪰ 0 for some λ ≥ 0 (S-procedure).

Each function returns :class:`ccbook.lmi._program.Lmi` objects whose builders read the named entries of
the value mapping, so the same conditions serve every design module.
"""

from __future__ import annotations

import numpy as np

from ccbook.lmi._program import Lmi, block

__all__ = ["inside_polytope", "inside_box", "sector_region", "contains_point", "contains_ball"]


def inside_polytope(b, X: str = "X1", label: str = "(23c)") -> list[Lmi]:
    """b_i X b_iᵀ ≤ 1 for each row b_i of ``b`` (one elementwise constraint per face)."""
    return [
        Lmi(f"{label}[{i}]", lambda v, b_i=b_i: b_i @ v[X] @ b_i - 1.0, strict=False, elementwise=True)
        for i, b_i in enumerate(b)
    ]


def inside_box(axes, X: str = "X1", faces: str = "faces", label: str = "(23c)") -> list[Lmi]:
    """b_i X b_iᵀ ≤ 1 for faces b_i = ±e_k/c_i bounding coordinate ``axes[i]``, as w_i X_kk ≤ 1.

    ``v[faces]`` holds w_i = 1/c_i² (a Parameter: the bounds move without a new compile).
    """
    return [
        Lmi(
            f"{label}[{i}]",
            lambda v, i=i, k=k: v[faces][i] * v[X][k, k] - 1.0,
            strict=False,
            elementwise=True,
        )
        for i, k in enumerate(axes)
    ]


def sector_region(p: int, X: str = "X1", Z: str = "Z", *, u2: str = "u2", label: str = "(23b)") -> list[Lmi]:
    """[X, Z_jᵀ; Z_j, u2_j] ⪰ 0 for each input j (u2 holds the squared limits)."""
    return [
        Lmi(
            f"{label}[{j}]" if p > 1 else label,
            lambda v, j=j: block([[v[X], v[Z][j : j + 1, :].T], [None, v[u2][j]]]),
            strict=False,
            positive=True,
        )
        for j in range(p)
    ]


def contains_point(point: str = "z0", X: str = "X1", label: str = "z0 in E(R)") -> Lmi:
    """[1, zᵀ; z, X] ⪰ 0 for the column vector ``v[point]`` of shape (n, 1)."""
    return Lmi(label, lambda v: block([[1.0, v[point].T], [None, v[X]]]), strict=False, positive=True)


def contains_ball(
    point: str = "x0", radius: str = "ball", X: str = "X1", lam: str = "lx", label: str = "x0 ball"
) -> Lmi:
    """[X, z0, εI; ⋆, 1 − λ, 0; ⋆, ⋆, λI] ⪰ 0: the ball of radius v[radius] around v[point] in ℰ(X⁻¹)."""

    def build(v):
        n = v[X].shape[0]
        eye = np.eye(n)
        return block(
            [
                [v[X], v[point], v[radius] * eye],
                [None, 1.0 - v[lam], np.zeros((1, n))],
                [None, None, v[lam] * eye],
            ]
        )

    return Lmi(label, build, strict=False, positive=True)
