"""Chapter 8's printed Lemma 7 point judged with numpy: a necessary condition of (70a) with (70c).

(70a) ≼ 0 gives χ11 = He{X1A_ψ} + BY + YᵀBᵀ + M ≼ 0 and (70c) gives M ≻ γX1X2⁻¹X1; together the
**Z-free necessary condition** He{X1A_ψ} + He{BY} + γX1PX1 ≺ 0 with A_ψ = A0 + A_max I, X1 = R⁻¹,
P = X2⁻¹, Y = KX1 (:func:`ccbook.lmi._necessary.zfree_margin`). It is evaluated at the printed R, P, K,
γ = 0.2, A_max = 0.5261, the printed A0 (117a), in both readings of the drift term: He{X1A_ψ} as
printed and He{A_ψX1}, the congruence form.
"""

from __future__ import annotations

import numpy as np

from ccbook.lmi._necessary import rounding_search, zfree_margin
from ccbook.lmi._record import Check
from ccbook.sim._unicycle import B
from ccbook.thesis.ch8 import A0, DATA, LEMMA7

__all__ = ["printed_lemma7_checks", "printed_lemma7_rounding"]


def printed_lemma7_checks() -> dict[str, Check]:
    """The verdicts on the printed Lemma 7 point of section 8.4, by reading of He{·}.

    Returns
    -------
    dict of str → Check
        ``(70a),(70c) He{X1 A_psi}`` and ``(70a),(70c) He{A_psi X1}``: value λ_max, passes when < 0.
    """
    A_psi = np.array(A0) + DATA["A_max"] * np.eye(3)
    R, P, K = (np.array(LEMMA7[k]) for k in ("R", "P", "K"))
    out = {}
    for order, text in (("XA", "He{X1 A_psi}"), ("AX", "He{A_psi X1}")):
        name = f"(70a),(70c) {text}"
        value = zfree_margin([A_psi], R, P, K, B, LEMMA7["gamma"], order=order)
        out[name] = Check(
            name, value < 0, value, f"λ_max({text} + He{{BY}} + γX1PX1) at the printed R, P, K: needs < 0"
        )
    return out


def printed_lemma7_rounding(order: str = "AX"):
    """The condition of :func:`printed_lemma7_checks` searched over the rounding box of the printed digits.

    R and P are printed to two decimals (±0.005 per entry), K to four (±0.00005)
    (:func:`ccbook.lmi._necessary.rounding_search`); ``order`` as in
    :func:`ccbook.lmi._necessary.zfree_margin`.

    Returns
    -------
    (float, (ndarray, ndarray, ndarray))
        The smallest λ_max found and the rounded point (R, P, K).
    """
    A_psi = np.array(A0) + DATA["A_max"] * np.eye(3)
    R, P, K = (np.array(LEMMA7[k]) for k in ("R", "P", "K"))
    return rounding_search([A_psi], R, P, K, B, LEMMA7["gamma"], half=(0.005, 0.005, 5e-5), order=order)
