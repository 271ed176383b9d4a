"""What chapter 3 printed: the numbers of section 3.4 (the perturbed pendulum under the law (14)).

Plain, read-only data, used by the side-by-side tables of notebook 03 (and notebook 02's projection
example), the tests and the case ``pendulum`` (the default of ``u_Imax``).

Examples
--------
>>> from ccbook.thesis import ch3
>>> ch3.PENDULUM["R"].shape, ch3.PENDULUM["u_Imax"]
((3, 3), 4.1761)
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

__all__ = ["PENDULUM"]


def _frozen(rows) -> np.ndarray:
    arr = np.array(rows, dtype=float)
    arr.setflags(write=False)
    return arr


#: Section 3.4 as printed: ℰ(R) and ℰ(P) of Theorem 1 ((23), R = X1⁻¹, P = X2⁻¹), the gain K = Y X1⁻¹,
#: the gain K_sim the simulations use, the projection R_p of ℰ(R) on (x1, x2) (section 3.3), the ISM
#: budget u_Imax of (20), u0max = u_max − u_Imax, and the γ and δ of (23a).
PENDULUM = MappingProxyType(
    {
        "R": _frozen([[41.4277, 5.1529, -45.8358], [5.1529, 1.9253, -4.9642], [-45.8358, -4.9642, 63.3021]]),
        "P": _frozen([[3.2452, 1.0895, -3.2507], [1.0895, 0.5252, -1.0206], [-3.2507, -1.0206, 3.6626]]),
        "K": _frozen([[-20.5211, -7.4427, 20.2369]]),
        "K_sim": _frozen([[-3.2637, -2.0919, 1.7694]]),
        "R_p": _frozen([[8.2389, 1.5585], [1.5585, 1.5360]]),
        "u_Imax": 4.1761,
        "u0max": 1.8239,
        "gamma": 50.0,
        "delta": 0.6809,
    }
)
