"""The hypotheses of a certified safe set ℛ of the feedback (37), evaluated in closed form with numpy.

Every form of the chapter-4 design (certified, dissipation, printed) is judged by these checks: the exact
worst case of V(ẑ₊) over ℛ on every affine piece of (35)+(37) (:mod:`ccbook.methods.interval._pieces`),
ℛ in 𝒳 at the samples and between them (:mod:`ccbook.methods.interval._intersample`), |û| ≤ u_max on ℛ,
and the sign conditions the predictor's inclusion and comparison bounds need.
"""

from __future__ import annotations

import numpy as np

from ccbook.lmi._record import Check
from ccbook.methods.interval._intersample import excursion_matrix, excursion_peak
from ccbook.methods.interval._pieces import closed_loop_pieces, input_peak, support, worst_level
from ccbook.methods.interval._predictor import SampledPredictor

__all__ = ["invariance_checks"]


def invariance_checks(sampled: SampledPredictor, matrices, *, faces, level: float) -> tuple[dict, dict]:
    """The hypotheses of the certificate of ℛ = {ẑᵀX1⁻¹ẑ ≤ level} under (37), each a :class:`Check`.

    Parameters
    ----------
    sampled : SampledPredictor
    matrices : mapping
        ``X1`` (diagonal), ``K0``, ``K1``, ``K2`` and ``S1`` of the design.
    faces : ndarray, shape (k, 2n)
        Interval faces r_i of 𝒳 (:func:`ccbook.methods.interval._safe_set.interval_faces`).
    level : float
        ρ of ℛ.

    Returns
    -------
    checks : dict of str → Check
        ``per_piece_worst_level``, ``safe_set_in_constraints``, ``input_bound_on_safe_set``,
        ``inter_sample_in_constraints``, ``predictor_metzler``, ``comparison_bounds_nonnegative``.
    facts : dict of str → float
        The numbers behind them (``worst_level``, ``worst_level_attained``, ``support_max``, ...).
    """
    ip = sampled.ip
    x = np.diag(np.asarray(matrices["X1"], dtype=float)) * float(level)
    pieces = closed_loop_pieces(sampled, matrices)
    upper, lower = worst_level(pieces.A, pieces.e, x)
    reach = float(np.max(support(np.asarray(faces, dtype=float), x)))
    u_ratio = float(np.max(input_peak(pieces, x) / sampled.u_max))
    excursion = float(np.max(excursion_peak(sampled, pieces, x, faces=faces)))
    W = ip.calA0 + ip.lipschitz
    off = ~np.eye(W.shape[0], dtype=bool)
    metzler = float(min(np.min(ip.calA0[off]), np.min(W[off])))
    low = float(min(np.min(sampled.Phi), np.min(excursion_matrix(sampled))))
    if sampled.dt is not None:
        low = min(low, float(np.min(np.eye(W.shape[0]) + sampled.dt * ip.calA0)))
    checks = {
        "per_piece_worst_level": Check(
            "per_piece_worst_level",
            float(upper.max()) <= 1.0,
            float(upper.max()),
            f"max over the {len(upper)} affine pieces of (35)+(37) of the exact worst case of V(ẑ₊)/ρ "
            "over ℛ ≤ 1: ℛ is invariant",
        ),
        "safe_set_in_constraints": Check(
            "safe_set_in_constraints",
            reach <= 1.0,
            reach,
            "max over ℛ of r_i ẑ ≤ 1: every interval of ℛ in 𝒳",
        ),
        "input_bound_on_safe_set": Check(
            "input_bound_on_safe_set",
            u_ratio <= 1.0,
            u_ratio,
            "max over ℛ of |û_j| / u_max,j ≤ 1 (Assumption 5)",
        ),
        "inter_sample_in_constraints": Check(
            "inter_sample_in_constraints",
            excursion <= 1.0,
            excursion,
            "max over ẑ_k ∈ ℛ and t ∈ (t_k, t_k + h] of r_i z(t) ≤ 1 (bound Γ*, Φ* of the predictor (31))",
        ),
        "predictor_metzler": Check(
            "predictor_metzler",
            metzler >= 0.0,
            metzler,
            "smallest off-diagonal entry of 𝒜0 and 𝒜0 + ℒ ≥ 0 (inclusion and comparison lemma)",
        ),
        "comparison_bounds_nonnegative": Check(
            "comparison_bounds_nonnegative",
            low >= 0.0,
            low,
            "smallest entry of Φ*, Γ* (and I + dt𝒜0 for the engine's Euler step) ≥ 0",
        ),
    }
    facts = {
        "worst_level": float(upper.max()),
        "worst_level_attained": float(lower.max()),
        "support_max": reach,
        "input_ratio": u_ratio,
        "inter_sample_peak": excursion,
    }
    return checks, facts
