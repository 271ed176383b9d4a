"""What chapter 4 printed: the numbers of section 4.4 (the interval-predictor example).

Plain, read-only data for notebook 04's side-by-side tables; the printed form of Lemma 6's LMIs is
:mod:`ccbook.thesis._lemma6`.

Examples
--------
>>> from ccbook.thesis import ch4
>>> len(ch4.VERTICES), ch4.LEMMA6["P"].shape
(4, (4,))
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

__all__ = ["VERTICES", "LEMMA6", "lemma6_point", "printed_alpha_limit"]


def _frozen(rows) -> np.ndarray:
    arr = np.array(rows, dtype=float)
    arr.setflags(write=False)
    return arr


#: The vertex matrices A_j of the polytopic description printed in section 4.4, shape (2, 2) each.
VERTICES = tuple(
    _frozen(m)
    for m in (
        [[0, 0.07], [0.14, 0]],
        [[0, 0.07], [-0.14, 0]],
        [[0, -0.07], [0.14, 0]],
        [[0, -0.07], [-0.14, 0]],
    )
)

#: The printed solution of Lemma 6 ((38a), (38b)) in section 4.4, each a vector of the diagonal (length 4):
#: P = X1⁻¹, the multipliers Q̃0, Q̃1, Q̃2 (q0, q1, q2), R̃0, R̃1, R̃2 (r0, r1, r2), and the gains K0, K1,
#: K2 and S1 of the law (36).
LEMMA6 = MappingProxyType(
    {
        key: _frozen(value)
        for key, value in {
            "P": [0.1778, 0.1211, 0.2446, 0.2565],
            "q0": [0.0059, 0.0019, 0.0086, 0.0074],
            "q1": [-0.0630, -0.0642, -0.0871, -0.0772],
            "q2": [-0.0862, -0.0769, -0.0602, -0.0621],
            "r0": [4017.5, 4125.8, 3937.8, 3840.2],
            "r1": [0.0894, 0.0737, 0.0431, 0.0541],
            "r2": [0.2254, 0.1771, 0.1173, 0.0891],
            "K0": [-0.206, -1.5403, -0.2802, -3.0885],
            "K1": [0.0004, 0, -0.1880, -0.0082],
            "K2": [0.0938, 0.0069, 0.0015, 0.0016],
            "S1": [0.0102, 0.0678, 0.0216, 0.1717],
        }.items()
    }
)


def lemma6_point() -> dict[str, np.ndarray]:
    """The printed solution of Lemma 6 as a point of the printed LMIs (:mod:`ccbook.thesis._lemma6`).

    x1 = 1/P (X1 = P⁻¹, shape (4,)), the multipliers q0, q1, q2, r0, r1, r2 as printed, r3 = 0 (not
    printed), and Y0…Y3 = X1 K0, X1 K1, X1 K2, X1 S1 (shape (4, 1)).
    """
    x1 = 1.0 / LEMMA6["P"]
    point = {k: np.array(LEMMA6[k]) for k in ("q0", "q1", "q2", "r0", "r1", "r2")}
    point.update(x1=x1, r3=np.zeros(x1.size))
    point.update({f"Y{i}": (x1 * LEMMA6[k]).reshape(-1, 1) for i, k in enumerate(("K0", "K1", "K2", "S1"))})
    return point


def printed_alpha_limit(x1) -> float:
    """The largest α for which the printed (38b), q0 + min(q1, q2) + 2 min(r1, r2) ≥ α x1, holds.

    At the printed multipliers, for the diagonal ``x1`` of X1 (1/P or P: the two readings of the text).
    """
    lhs = LEMMA6["q0"] + np.minimum(LEMMA6["q1"], LEMMA6["q2"]) + 2 * np.minimum(LEMMA6["r1"], LEMMA6["r2"])
    return float(np.min(lhs / np.asarray(x1, dtype=float)))
