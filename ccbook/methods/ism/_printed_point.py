"""Chapter 7's printed design points judged with numpy: Lemma 11's (114a) and Theorem 4's (115).

The printed R, P, K of section 7.5 (lemniscate and sine) are tested against the **Z-free necessary
condition** of (114a) (:func:`ccbook.lmi._necessary.zfree_margin`): ψ + γX1PX1 ≺ 0 with X1 = R⁻¹,
X2 = P⁻¹, Y = KX1. The printed form has the single matrix A0 + A_maxΓ in ψ (A_max = 0.216); the valid
form one matrix per vertex A0 + ΓA_j. Theorem 4's (115) asks κ + w̄ + F_max + A_max e_max ≤ u_I,i max
for both channels; with the printed numbers even κ + F_i max alone (w̄, A_max e_max ≥ 0 left out)
exceeds the printed u_I,i max.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import cvxpy as cp
import numpy as np

from ccbook.lmi._farkas import FarkasCertificate, infeasibility_certificate
from ccbook.lmi._necessary import rounding_search, zfree_margin
from ccbook.lmi._record import Check
from ccbook.methods.ism._law import projector, sliding_matrix
from ccbook.sim._unicycle import B
from ccbook.thesis.ch7 import A0, BOUNDS, printed_vertex

__all__ = [
    "sliding_vertices",
    "printed_lemma11_checks",
    "design_zfree_margin",
    "printed_lemma11_rounding",
    "printed_lemma11_full",
]


def sliding_vertices(model) -> list:
    """The vertices A0 + ΓA_j of the sliding-mode dynamics (112) (Γ = I − BBᵀ), each shape (3, 3)."""
    Gamma = projector(B, sliding_matrix(B))
    return [model.A0 + Gamma @ Aj for Aj in model.vertices]


def design_zfree_margin(design, model) -> float:
    """The Z-free condition of the valid (114a) at a design's R, P, K, γ (the vertices of ``model``)."""
    m = design.matrices
    return zfree_margin(sliding_vertices(model), m["R"], m["P"], m["K"], B, design.scalars["gamma"])


def printed_lemma11_checks(printed: Mapping[str, Any], model=None) -> dict[str, Check]:
    """The verdicts on one printed point (``ccbook.thesis.ch7.LEMNISCATE`` or ``SINE``), by name.

    Parameters
    ----------
    printed : mapping
        ``R``, ``P``, ``K``, ``gamma``, ``kappa``, ``u_Imax`` as printed.
    model : PolytopicModel, optional
        The LPV vertices of the valid form (:func:`ccbook.sim._unicycle_lpv.umr_lpv`); without it the
        valid-form row is left out.

    Returns
    -------
    dict of str → Check
        ``(114a) printed, Z-free`` (value λ_max, passes when < 0), ``(114a) valid, Z-free`` (with
        ``model``), ``(115) channel i`` (value κ + F_i max − u_I,i max, passes when ≤ 0).
    """
    R, P, K, gamma = printed["R"], printed["P"], printed["K"], printed["gamma"]
    Gamma = projector(B, sliding_matrix(B))
    shift = printed_vertex(A0, BOUNDS["A2_max"], Gamma)
    rows = [
        ("(114a) printed, Z-free", zfree_margin([shift], R, P, K, B, gamma), "ψ = He{(A0 + A_maxΓ)X1 + BY}")
    ]
    if model is not None:
        rows.append(
            (
                "(114a) valid, Z-free",
                zfree_margin(sliding_vertices(model), R, P, K, B, gamma),
                "one ψ per A0 + ΓA_j",
            )
        )
    out = {
        name: Check(name, value < 0, value, f"λ_max(ψ + γX1PX1) at the printed R, P, K, {what}: needs < 0")
        for name, value, what in rows
    }
    for i, f in enumerate((BOUNDS["F1_max"], BOUNDS["F2_max"])):
        name = f"(115) channel {i + 1}"
        excess = printed["kappa"] + f - printed["u_Imax"][i]
        out[name] = Check(
            name,
            excess <= 0,
            excess,
            f"κ + F_{i + 1}max − u_I{i + 1}max (w̄, A_max e_max left out): needs ≤ 0",
        )
    return out


def printed_lemma11_rounding(printed: Mapping[str, Any]):
    """The printed (114a)'s Z-free condition searched over the rounding box of the printed digits.

    R and P are printed to two decimals (±0.005 per entry), K to four (±0.00005):
    :func:`ccbook.lmi._necessary.rounding_search` with the printed A0 + A_maxΓ.

    Returns
    -------
    (float, (ndarray, ndarray, ndarray))
        The smallest λ_max found (negative: some rounding of the printed digits satisfies the condition)
        and that rounded point (R, P, K).
    """
    Gamma = projector(B, sliding_matrix(B))
    shift = printed_vertex(A0, BOUNDS["A2_max"], Gamma)
    R, P, K = printed["R"], printed["P"], printed["K"]
    return rounding_search([shift], R, P, K, B, printed["gamma"], half=(0.005, 0.005, 5e-5))


def printed_lemma11_full(printed: Mapping[str, Any], point=None) -> FarkasCertificate:
    """A Farkas certificate that no Z, δ̄ ⪰ 0 satisfy the printed (114a) ⪯ 0 with (114b) at a point.

    X1 = R⁻¹, X2 = P⁻¹, Y = KX1 are fixed by the point (default: the printed R, P, K; or a rounded point
    from :func:`printed_lemma11_rounding`); Z (2×3) and δ̄ = diag(δ1, δ2) are free. The strict
    inequalities of the thesis are relaxed (≺ to ⪯, δ > 0 to δ ≥ 0), so a certificate of the relaxed
    system is one of the printed system too. (114c) does not involve Z, δ̄ and is checked apart.

    Parameters
    ----------
    printed : mapping
        ``R``, ``P``, ``K``, ``gamma``, ``u0max`` as printed.
    point : (R, P, K), optional
        Another point (the rounding box's), each as printed in shape.

    Returns
    -------
    FarkasCertificate
    """
    R, P, K = (np.asarray(M, float) for M in (point or (printed["R"], printed["P"], printed["K"])))
    X1, X2 = np.linalg.inv(R), np.linalg.inv(P)
    X1, X2 = 0.5 * (X1 + X1.T), 0.5 * (X2 + X2.T)
    Y, g = K @ X1, float(printed["gamma"])
    A = printed_vertex(A0, BOUNDS["A2_max"], projector(B, sliding_matrix(B)))
    psi = A @ X1 + X1 @ A.T + B @ Y + (B @ Y).T
    Z, d = cp.Variable((2, 3)), cp.Variable(2, nonneg=True)
    C = B @ cp.diag(d) - Y.T + Z.T
    chi1 = cp.bmat(
        [[psi, C, g * X1], [C.T, -2 * cp.diag(d), np.zeros((2, 3))], [g * X1, np.zeros((3, 2)), -g * X2]]
    )
    cons = [0.5 * (chi1 + chi1.T) << 0]
    for i, u in enumerate(printed["u0max"]):
        chi2 = cp.bmat([[X1, Z[i : i + 1, :].T], [Z[i : i + 1, :], np.array([[float(u) ** 2]])]])
        cons.append(0.5 * (chi2 + chi2.T) >> 0)
    return infeasibility_certificate(cp.Problem(cp.Minimize(0), cons))
