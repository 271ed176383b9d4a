"""What chapter 8 printed (section 8.4, the QBot2 experiment): data, designs and Table 4.

Plain data with the thesis's equation and table numbers; nothing is computed here. The case
``umr-et`` (:mod:`ccbook.cases.umr_et`) computes every quantity and shows it beside these.
"""

from __future__ import annotations

__all__ = ["CH8", "DATA", "LEMMA7", "LEMMA9", "THRESHOLD", "TABLE4", "A0", "A_J"]

#: Section 8.4's data: reference (lemniscate), its printed bounds, start, constraints, slips.
DATA = {
    "omega0": 0.15,
    "omega_d_bar": 1.1663,  # ω̄_d as printed
    "v_d_min": 0.1392,  # v̲_d as printed
    "v_d_max": 0.4472,  # v̄_d as printed
    "pose0": (0.5, -1.4, 0.0),  # x0 [m], y0 [m], θ0 [rad]
    "e0": (1.5708, 0.2, 1.4),  # e1(0), e2(0), e3(0) as printed
    "x_range": (-1.5, 1.5),
    "y_range": (-1.5, 1.5),
    "v_max": 0.7,
    "omega_max": 3.0,
    "xy": 6.0,  # \overline{xy} = (x_max − x_min) + (y_max − y_min)
    "tau_bar": (4.1663, 1.4472),  # τ̄1, τ̄2 of (103) as printed in the text
    "tau_max_lemma7": (4.1663, 1.1472),  # τ_1max, τ_2max used for Lemma 7
    "d_max": 0.03,
    "F_max": 1.65,
    "A_max": 0.5261,
    "h_min": 0.001,
    "h_bar": 0.2,
}

#: (117): the A0 and A_j the thesis says chapter 8 reuses ("obtained as in (117)").
A0 = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
A_J = (
    ((0.0, 0.0, 0.0), (0.0, 0.0, 5.4), (-5.4, 5.4, 0.0)),
    ((0.0, 0.0, 0.0), (0.0, 0.0, 5.4), (5.4, -5.4, 0.0)),
    ((0.0, 0.0, 0.0), (0.0, 0.0, -5.4), (5.4, 5.4, 0.0)),
    ((0.0, 0.0, 0.0), (0.0, 0.0, -5.4), (-5.4, -5.4, 0.0)),
)

#: Lemma 7 (event-triggered part): constants and the printed solution.
LEMMA7 = {
    "delta": (1.5039, 1.2501),
    "gamma": 0.2,
    "R": ((0.33, 0.00, 0.14), (0.00, 0.37, 0.00), (0.14, 0.00, 0.32)),
    "P": ((0.62, -0.01, 0.27), (-0.01, 0.66, -0.01), (0.27, -0.01, 0.56)),
    "K": ((-1.6165, 0.0069, -1.2105), (0.0080, -0.9458, 0.0022)),
}

#: Lemma 9 (periodic part): constants and the printed solution.
LEMMA9 = {
    "h_min": 0.001,
    "gamma2": 0.2,
    "epsilon": 0.5,
    "P1": ((0.57, -0.01, -0.23), (-0.01, 0.75, -0.01), (-0.23, -0.01, 0.81)),
    "P2": ((0.61, 0.00, -0.19), (0.00, 0.78, -0.01), (-0.19, -0.01, 0.77)),
    "K2": ((-2.0962, 0.0110, -0.7544), (0.0211, -1.9829, 0.0094)),
    "h_bar": 0.2,
}

#: The threshold of (74): ε and R_s = ε⁻¹ I3 as printed.
THRESHOLD = {"varepsilon": 0.1401, "R_s": 7.1352}

#: Table 4: RMS of the tracking errors on the QBot2 (experimental), max / min / mean.
TABLE4 = {
    "e_theta_deg": {"max": 90.8425, "min": 0.0061, "mean": 11.7743},
    "e_xy_m": {"max": 1.5900, "min": 6.0274e-6, "mean": 0.1272},
}

#: Everything above in one mapping (the public name ``ccbook.CH8``).
CH8 = {
    "data": DATA,
    "A0": A0,
    "A_j": A_J,
    "lemma7": LEMMA7,
    "lemma9": LEMMA9,
    "threshold": THRESHOLD,
    "table4": TABLE4,
}
