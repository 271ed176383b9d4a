"""The hypotheses of Lemma 5 / Theorem 1 beyond the LMIs, checked with numpy at a returned point.

``set_checks`` tests the set facts the proof uses (ℰ(R) ⊂ 𝒫, z(0) ∈ ℰ(R), Lemma 3's region, the
attractive set inside the safe set and the equilibrium inside the attractive set). ``valid_at_point``
judges a design in the printed form by the valid conditions: it evaluates the valid (23a) (with the
γ column, and the unmatched-disturbance column when there is one) at the printed form's point.
``applied_law`` names the law a certificate covers: the proofs of Theorems 1 and 4 rest on ideal
sliding, s ≡ 0 from s(0) = 0, which the discontinuous law gives and its boundary-layer version does not.

Notes
-----
The boundary layer. With ṡ = u_I + φ, ‖φ‖ ≤ ζ − κ (Lemma 10; Lemma 4: |φ| ≤ ρ − α in the units of
u), the continuous law u_I = −ζ s/(‖s‖ + ε) of (116) (or (25), ε = τ) gives

    d‖s‖/dt ≤ −ζ‖s‖/(‖s‖ + ε) + ζ − κ = ζε/(‖s‖ + ε) − κ,

negative once ‖s‖ > ε(ζ/κ − 1): from s(0) = 0, ‖s‖ ≤ s̄ = ε(ζ̄/κ − 1) while ζ ≤ ζ̄. The error then obeys
ė = (sliding dynamics) + Bṡ, with ṡ as large as 2ζ, not ~ s̄: at s = 0 the continuous law is zero, so
ṡ = φ and a start on ∂ℰ(R) is pushed out at once. What the LMIs prove is the invariance of ℰ(R)
for ẽ = e − Bs; e itself is only within s̄ of it (e.g. 1.04–1.05 in level on ``umr-lemniscate`` at
ε = 0.01, issue 18). The check reports s̄ for the continuous law and fails: solved, not certified.
"""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.lmi._program import recheck
from ccbook.lmi._record import Check, Design

__all__ = ["set_checks", "valid_at_point", "applied_law"]


def set_checks(aem, design: Design, r=0.0, *, z0=None) -> dict[str, Check]:
    """Set-level facts for an :class:`~ccbook.methods.ism._aem.AemProblem` and one of its designs."""
    R, K = design.matrices["R"], design.matrices["K"]
    safe = Ellipsoid(R)
    out = {}
    worst = float(np.max(aem.polytope.ellipsoid_margins(safe)))
    out["safe_set_in_constraints"] = Check(
        "safe_set_in_constraints", worst <= 1.0, worst, "max_i b_i z over ℰ(R) ≤ 1"
    )
    if z0 is not None:
        lev = safe.level(np.asarray(z0, float))
        out["x0_in_safe_set"] = Check("x0_in_safe_set", lev <= 1.0, lev, "z(0)ᵀ R z(0) ≤ 1")
    if "G0" in design.matrices:
        G0 = design.matrices["G0"]
        reach = float(
            np.max(np.sqrt(np.einsum("ij,jk,ik->i", G0, safe.inverse, G0)) / design.matrices["u0max"])
        )
        out["sector_region"] = Check(
            "sector_region", reach <= 1.0, reach, "max |G0 z| / u0max over ℰ(R) ≤ 1: Lemma 3 applies"
        )
    level = aem.level(r, design.form)
    if aem.F is not None and level > 0 and "P" in design.matrices:
        attractive = Ellipsoid(design.matrices["P"] / level)
        top = safe.max_level_on(attractive)
        out["attractive_in_safe_set"] = Check(
            "attractive_in_safe_set", top <= 1.0, top, "max of zᵀRz over ℰ(P_r) ≤ 1 (Remark 2)"
        )
        zc = [np.linalg.solve(A + aem.B @ K, -aem.F[:, 0] * r) for A in aem.vertices]
        lev = float(max(attractive.level(z) for z in zc))
        out["equilibrium_in_attractive_set"] = Check(
            "equilibrium_in_attractive_set", lev <= 1.0, lev, "z_cᵀ P_r z_c ≤ 1 for every vertex"
        )
    return out


_LAMBDAS = np.logspace(-6, 6, 121)


def valid_at_point(aem, point, values, *, lambdas=_LAMBDAS) -> dict[str, Check]:
    """The valid (23a) at a printed-form point: one check per vertex, value λ_max (must be ≤ −margin/2).

    ``point`` holds X1, X2, Y, Z, s; ``values`` the Parameters of the printed-form solve. With an
    unmatched uncertainty the valid form has the Young multiplier λ, which the printed form lacks:
    the best of ``lambdas`` is used (any λ that passes proves the valid LMI).
    """
    vals = dict(values)
    vals["r2"] = aem.level(0.0, "valid") + values.get("r2", 0.0)
    if aem.q and "Dw" not in vals:
        vals["Dw"] = np.zeros((aem.B.shape[0], aem.q))
    decrease = [lmi for lmi in aem.valid_lmis if lmi.name.startswith("(23a)")]
    uses_lambda = aem.E is not None and np.linalg.norm(aem.Gamma @ aem.E) > 1e-10
    out = {}
    for lmi in decrease:
        trials = lambdas if uses_lambda else [None]
        best = min(
            (recheck([lmi], {**point, **vals, "lam": lam}, aem.margin)[lmi.name] for lam in trials),
            key=lambda m: m.max_eig,
        )
        name = f"valid {lmi.name} at the printed-form point"
        out[name] = Check(
            name,
            best.passed,
            best.max_eig,
            f"λ_max of the valid {lmi.name} (γX1, −γX2 column) ≤ {best.bound:.1e}",
        )
    return out


#: the equations of the discontinuous law and of its boundary-layer version, by chapter
LAWS = {3: ("(18)", "(25)", "|s| ≤ τ(ρ̄/α − 1)"), 7: ("(109)", "(116)", "‖s‖ ≤ ε(ζ̄/κ − 1)")}


def applied_law(mode: str, *, chapter: int, peak: float, margin: float, width: float) -> Check:
    """``applied_law``: holds only for the discontinuous ISM, the law the proof of ideal sliding covers.

    Parameters
    ----------
    mode : {"ism", "ism-continuous", "linear"}
        The law simulated.
    chapter : {3, 7}
        Which equations the detail names (:data:`LAWS`).
    peak : float
        ζ̄ (or ρ̄): the largest gain on the safe set.
    margin : float
        κ (or α): the reaching margin.
    width : float
        ε of (116) (or τ of (25)).

    Returns
    -------
    Check
        Passed for ``"ism"`` (value 0: s ≡ 0); failed for ``"ism-continuous"`` with value the
        boundary-layer bound s̄ = ε(ζ̄/κ − 1) of ‖s‖ (module notes), and for ``"linear"`` (no sliding
        mode, value None).
    """
    sharp, smooth, layer = LAWS[chapter]
    if mode == "ism":
        detail = f"the law applied is the discontinuous ISM {sharp}: s ≡ 0 from s(0) = 0, as the proof needs"
        return Check("applied_law", True, 0.0, detail)
    if mode == "ism-continuous":
        bound = float(width * (peak / margin - 1.0))
        detail = (
            f"the law applied is the boundary layer {smooth}: {layer} = {bound:.3g}, not s ≡ 0, "
            f"and ė gains Bṡ, which the LMIs do not cover: solved, not certified "
            f"(the certificate is {sharp}'s)"
        )
        return Check("applied_law", False, bound, detail)
    detail = f"the law applied is u0 = Kz alone: no sliding mode, the certificate is {sharp}'s"
    return Check("applied_law", False, None, detail)
