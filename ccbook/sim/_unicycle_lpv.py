"""The LPV description (104) of the unicycle's tracking-error dynamics (101), shared by chapters 7 and 8.

Notes
-----
The error dynamics (101)/(119) have A(ρ1) = ρ11 E1 + ρ12 E2 with E1 = e3←e1 (entry (3, 1)) and E2
the rotation e2 ← e3, e3 ← −e2, where ρ11 = v_d sinc e1 and ρ12 = (1 + d1)ω. On the admissible set
the parameters are bounded:

- ρ12 ∈ [−(1 + d_max)ω_max, (1 + d_max)ω_max] (|ω| ≤ ω_max, −1 < d1 ≤ d_max);
- ρ11 ∈ [v̲_d s̲, v̄_d] with s̲ = min sinc e1: sinc(ē1) > 0 on |e1| ≤ ē1 < π, or −0.2172 (at
  e1 ≈ 4.493) with e1 unconstrained, where the lower end becomes v̄_d s̲ < 0.

The convex polytopic method (:mod:`ccbook.core._lpv`) writes A(ρ1) = A0 + Σ_j α_j A_j (104) with
A0 = c E1 and the four A_j at the corners of the (ρ11 − c, ρ12) box. The split c is a modelling
choice: it moves matrix weight between A0 and the A_j (so ‖A_j‖ and the printed A_max change), while
the vertex systems A0 + A_j = ρ11^(j) E1 + ρ12^(j) E2 and the weights α_j(ρ1) do not. Chapter 7
takes c at the middle of the ρ11 range (A0 Metzler and (A0, B) controllable, Assumption 9), chapter
8 at its lower end (Assumption 7, ρ11 > 0 there). The printed (117) has A0 = E1 and ±5.4 entries.

The slip term (101) is ‖F(ρ2) d‖ = ‖(ω d1, v d2)‖ ≤ d_max √(v_max² + ω_max²) for |d_i| ≤ d_max,
|v| ≤ v_max, |ω| ≤ ω_max (:func:`f_max`); the printed F_max = d_max max(v_max, ω_max) (Lemma 10,
chapter 8) is smaller and not a bound of that 2-norm.
"""

from __future__ import annotations

import numpy as np

from ccbook._validation import as_positive
from ccbook.core._lpv import PolytopicModel, Scheduling, polytopic_model
from ccbook.errors import InvalidInput
from ccbook.sim._unicycle import sinc

__all__ = ["E1", "E2", "SINC_MIN", "rho_ranges", "vertex_model", "umr_lpv", "f_max"]

#: min over e1 of sin(e1)/e1, at the first root of tan e1 = e1 (e1 ≈ 4.4934)
SINC_MIN = float(np.sin(4.493409457909064) / 4.493409457909064)

E1 = np.zeros((3, 3))
E1[2, 0] = 1.0
E2 = np.zeros((3, 3))
E2[1, 2], E2[2, 1] = 1.0, -1.0


def rho_ranges(v_range, omega_max: float, d_max: float, *, e1_bar: float | None = None):
    """The ranges of ρ11 = v_d sinc e1 and ρ12 = (1 + d1)ω of (101) on the admissible set.

    Parameters
    ----------
    v_range : (float, float)
        v̲_d, v̄_d of (98), 0 < v̲_d ≤ v̄_d.
    omega_max : float
        ω_max of 𝒲.
    d_max : float
        Slip bound, 0 ≤ d_max < 1.
    e1_bar : float, optional
        |e1| ≤ ē1 < π on the safe set; ``None`` for e1 unconstrained (as printed).

    Returns
    -------
    rho11, rho12 : (float, float)
        (v̲_d s̲ or v̄_d s̲, v̄_d) and (−(1 + d_max)ω_max, (1 + d_max)ω_max).
    """
    v_lo, v_hi = (float(v) for v in v_range)
    if not 0 < v_lo <= v_hi:
        raise InvalidInput("v_range", v_range, "needs 0 < v̲_d ≤ v̄_d (the reference must keep moving)")
    omega_max = as_positive("omega_max", omega_max)
    if not 0 <= d_max < 1:
        raise InvalidInput("d_max", d_max, "must satisfy 0 ≤ d_max < 1 (a slip may not reverse an input)")
    if e1_bar is None:
        s_lo = SINC_MIN
    else:
        if not 0 < e1_bar < np.pi:
            raise InvalidInput("e1_bar", e1_bar, "must lie in (0, π) (sinc e1 > 0 on the safe set)")
        s_lo = sinc(float(e1_bar))
    w = (1.0 + d_max) * omega_max
    return (v_lo * s_lo if s_lo >= 0 else v_hi * s_lo, v_hi), (-w, w)


def vertex_model(rho11, rho12, *, a0: str = "middle") -> PolytopicModel:
    """A0 = c E1 and the four A_j of (104) from the ranges of ρ11 and ρ12.

    Parameters
    ----------
    rho11, rho12 : (float, float)
        Lower and upper ends (:func:`rho_ranges`), lower < upper.
    a0 : {"middle", "lower"}
        Where c sits in the ρ11 range: the middle (chapter 7) or the lower end (chapter 8).

    Returns
    -------
    PolytopicModel
        ``weights`` and ``matrix`` take ρ1 = (ρ11, ρ12) of shape (..., 2); the vertices are in the
        order (ρ11, ρ12) = (lo, lo), (lo, hi), (hi, lo), (hi, hi).
    """
    lo, hi = rho11
    if a0 == "middle":
        c = 0.5 * (lo + hi)
    elif a0 == "lower":
        c = lo
    else:
        raise InvalidInput("a0", a0, "must be 'middle' or 'lower'")
    terms = [
        Scheduling(f"v_d sinc e1 − {c:.4g} at (3, 1)", E1, lambda r: r[..., 0] - c, lo - c, hi - c),
        Scheduling("(1 + d1) ω at (2, 3), −(1 + d1) ω at (3, 2)", E2, lambda r: r[..., 1], *rho12),
    ]
    return polytopic_model(c * E1, terms)


def umr_lpv(
    v_range, omega_max: float, d_max: float, *, e1_bar: float | None = None, a0: str = "middle"
) -> PolytopicModel:
    """A0 and the four A_j of (104) derived from the reference and velocity bounds.

    Parameters
    ----------
    v_range, omega_max, d_max, e1_bar
        As in :func:`rho_ranges`.
    a0 : {"middle", "lower"}
        As in :func:`vertex_model`.

    Returns
    -------
    PolytopicModel
        ``weights`` and ``matrix`` take ρ1 = (ρ11, ρ12) of shape (..., 2).

    Examples
    --------
    >>> model = umr_lpv((0.1044, 0.3354), omega_max=3.0, d_max=0.8)
    >>> float(abs(model.vertices[:, 1, 2]).max())  # (1 + d_max)ω_max, as in (117)
    5.4
    """
    rho11, rho12 = rho_ranges(v_range, omega_max, d_max, e1_bar=e1_bar)
    return vertex_model(rho11, rho12, a0=a0)


def f_max(d_max: float, v_max: float, omega_max: float, *, form: str = "valid") -> float:
    """F_max ≥ ‖F(ρ2) d‖ = ‖(ω d1, v d2)‖ for |d_i| ≤ d_max, |v| ≤ v_max, |ω| ≤ ω_max.

    ``"valid"``: d_max·√(v_max² + ω_max²) (the 2-norm the unit-vector law needs); ``"thesis"``:
    the printed d_max·max(v_max, ω_max) of Lemma 10 and chapter 8, which is smaller.

    Parameters
    ----------
    d_max : float
        The bound of the slips |d_i|.
    v_max, omega_max : float
        The bounds of |v| [m/s] and |ω| [rad/s] on the region.
    form : {"valid", "thesis"}
        The 2-norm bound or the printed one.

    Returns
    -------
    float
        F_max.
    """
    if form == "thesis":
        return float(d_max * max(v_max, omega_max))
    return float(d_max * np.hypot(v_max, omega_max))
