"""What chapter 7 printed (section 7.5): the LPV matrices (117), the bounds, the two experiments, Tables 2-3.

Plain data with the equation and table numbers, plus the printed form of Lemma 11's (114a): one
sliding-mode matrix A0 + A_max·Γ (the A_max shift). Which of these numbers follow from the stated
data, and which do not, is worked out in notebook 07 and :mod:`ccbook.methods.ism._lemma11`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["A0", "A_VERTICES", "BOUNDS", "LEMNISCATE", "SINE", "TABLES", "printed_vertex"]

#: (117a)
A0 = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])

#: (117b)-(117c), in the printed order A1 … A4
A_VERTICES = np.array(
    [
        [[0.0, 0.0, 0.0], [0.0, 0.0, 5.4], [-5.4, 5.4, 0.0]],
        [[0.0, 0.0, 0.0], [0.0, 0.0, 5.4], [5.4, -5.4, 0.0]],
        [[0.0, 0.0, 0.0], [0.0, 0.0, -5.4], [5.4, 5.4, 0.0]],
        [[0.0, 0.0, 0.0], [0.0, 0.0, -5.4], [-5.4, -5.4, 0.0]],
    ]
)

#: section 7.5: velocity limits, the slip bound and the bounds computed from them
BOUNDS = {
    "v_max": 0.7,
    "omega_max": 3.0,
    "d_max": 0.8,
    "d1": "0.01 cos t + 0.01",
    "d2": "0.02 sin t + 0.01",
    "F1_max": 2.4,
    "F2_max": 0.56,
    "A1_max": 0.0,
    "A2_max": 0.216,
    "sample_time": 0.001,
}

#: section 7.5.1 (lemniscate x_d = cos ω0t, y_d = sin 2ω0t)
LEMNISCATE = {
    "omega0": 0.15,
    "pose0": (1.4, 0.0, 0.0),
    "x_bounds": (-1.5, 1.5),
    "y_bounds": (-1.5, 1.5),
    "delta": (1.6374, 1.2089),
    "gamma": 0.3,
    "xy": 6.0,
    "kappa": 0.5,
    "tau_max": (4.1663, 1.1472),
    "u_Imax": (2.64, 0.831),
    "u0max": (1.5263, 0.3162),
    "R": np.array([[0.31, 0.00, 0.12], [0.00, 0.38, 0.00], [0.12, 0.00, 0.30]]),
    "P": np.array([[0.47, 0.00, 0.19], [0.00, 0.45, 0.00], [0.19, 0.00, 0.41]]),
    "K": np.array([[-0.9988, -0.0015, -1.1312], [0.0043, -0.6173, 0.0056]]),
    "figures": (33, 34, 35, 36, 37),
    "table": 2,
}

#: section 7.5.2 (sine x_d = ω0t, y_d = sin 2ω0t; x not constrained)
SINE = {
    "omega0": 0.15,
    "pose0": (0.5, 0.75, 0.0),
    "x_bounds": (-math.inf, math.inf),
    "y_bounds": (-1.0, 1.0),
    "delta": (0.8679, 0.6184),
    "gamma": 0.3,
    "xy": 3.0,
    "kappa": 0.5,
    "tau_max": (3.4, 0.9236),
    "u_Imax": (2.64, 0.831),
    "u0max": (0.76, 0.0926),
    "R": np.array([[0.54, 0.00, 0.21], [0.00, 0.70, 0.00], [0.21, 0.00, 0.51]]),
    "P": np.array([[0.80, 0.00, 0.33], [0.00, 0.80, 0.00], [0.33, 0.00, 0.70]]),
    "K": np.array([[-1.0128, -0.0026, -1.1459], [0.0074, -0.6554, 0.0101]]),
    "figures": (38, 39, 40, 41),
    "table": 3,
}

#: Tables 2 and 3: max, min, mean of e_θ,RMS [deg] and e_xy,RMS [m] on the QBot2 (experiments)
TABLES = {
    "lemniscate": {"e_theta": (91.6962, 8.6574e-4, 3.7128), "e_xy": (0.4000, 3.0932e-6, 0.0263)},
    "sine": {"e_theta": (63.4322, 2.1622e-5, 2.7158), "e_xy": (0.5000, 7.4721e-8, 0.0245)},
}


def printed_vertex(A0_matrix, a_max: float, Gamma) -> np.ndarray:
    """The one sliding-mode matrix of the printed (114a): ψ = He{(A0 + ΓA_max)X1 + B̄Y}.

    A_max is the scalar of Lemma 10, so the printed shift is A0 + A_max·Γ. It is not a bound on
    A0 + Γ Σ_j α_j A_j (a scalar times Γ is not an upper bound of matrices in the LMI order); the
    valid form has one LMI per vertex A0 + ΓA_j.
    """
    return np.asarray(A0_matrix, float) + float(a_max) * np.asarray(Gamma, float)
