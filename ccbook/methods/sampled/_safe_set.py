"""The set-level hypotheses of Lemma 7 / Theorem 3, checked with numpy at a returned point."""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.lmi._record import Check

__all__ = ["lemma7_checks"]


def lemma7_checks(polytope, R, X1, *, K, G0, P, lim, box, x0) -> dict[str, Check]:
    """x0 ∈ ℰ(R), ℰ(R) in the constraints and the LPV box, Lemma 3, the unsaturated hold, ℰ(P) ⊂ ℰ(R).

    Parameters
    ----------
    polytope : Polytope
    R, X1, P : ndarray (n, n)
        ℰ(R), X1 = R⁻¹, the switching set ℰ(P).
    K, G0 : ndarray (p, n)
    lim : ndarray (p,)
        u_max per input.
    box : ndarray (n,)
        Box of the polytopic description.
    x0 : ndarray (n,)
    """
    safe, switch = Ellipsoid(R), Ellipsoid(P)
    sector = np.sqrt(np.einsum("ij,jk,ik->i", G0, X1, G0)) / lim
    worst = float(np.max(polytope.ellipsoid_margins(safe)))
    inbox = float(np.max(np.sqrt(np.diag(X1)) / box))
    lev = float(safe.level(x0))
    reach = np.sqrt(np.einsum("ij,jk,ik->i", K, X1, K)) / lim
    gap = float(np.linalg.eigvalsh(X1 - np.linalg.inv(P))[0])
    checks = {
        "x0_in_safe_set": Check("x0_in_safe_set", lev <= 1.0 + 1e-9, lev, "x0ᵀ R x0 ≤ 1"),
        "safe_set_in_constraints": Check(
            "safe_set_in_constraints", worst <= 1.0 + 1e-9, worst, "max_i b_i x over ℰ(R) ≤ 1, (70e)"
        ),
        "safe_set_in_box": Check(
            "safe_set_in_box", inbox <= 1.0 + 1e-9, inbox, "ℰ(R) inside the box of the LPV description"
        ),
        "sector_region": Check(
            "sector_region",
            bool(np.all(sector <= 1.0 + 1e-9)),
            float(np.max(sector)),
            "max_i |G0_i x| / u_max,i over ℰ(R) ≤ 1: Lemma 3 applies in ℰ(R), (70b)",
        ),
        "hold_unsaturated": Check(
            "hold_unsaturated",
            bool(np.all(reach <= 1.0 + 1e-9)),
            float(np.max(reach)),
            "max_i |K_i x| / u_max,i over ℰ(R) ≤ 1: σ(Kx(t_k)) = Kx(t_k), the hold Lemma 8 analyses",
        ),
        "(70d)": Check("(70d)", gap > 0, gap, "λ_min(X1 − X2) > 0: ℰ(P) ⊂ ℰ(R)"),
        "switching_set_in_safe_set": Check(
            "switching_set_in_safe_set",
            safe.contains_ellipsoid(switch, tol=1e-9),
            safe.max_level_on(switch),
            "max of xᵀRx over ℰ(P) ≤ 1",
        ),
    }
    return checks
