"""The parameters of cases ``umr-lemniscate`` and ``umr-sine`` (section 7.5): one table, two references.

The defaults are the workbook's certified setting (d_max = 0.03, κ = 0.05, a start near the reference,
the discontinuous law (109): the proof of Theorem 4 is one of ideal sliding, which the boundary layer
(116) does not give); the thesis's setting (with (116), as the experiments of section 7.5) is
``UmrCase.thesis_setting``.
"""

from __future__ import annotations

import math

from ccbook.cases._param import Param
from ccbook.methods.ism._unit_vector import MODES
from ccbook.thesis.ch7 import BOUNDS

__all__ = ["case_params"]


def case_params(printed: dict, walls: tuple, pose0: tuple) -> tuple[Param, ...]:
    """The parameters of a reference's case: its printed numbers, workspace walls and initial pose."""
    return (
        Param(
            "v_max", BOUNDS["v_max"], "linear speed limit |v| ≤ v_max [m/s]", low=0.0, slider=(0.4, 1.2, 0.05)
        ),
        Param(
            "omega_max",
            BOUNDS["omega_max"],
            "turn-rate limit |ω| ≤ ω_max [rad/s]",
            low=0.0,
            slider=(1.0, 4.0, 0.1),
        ),
        Param(
            "d_max",
            0.03,
            "design slip bound |d_i| ≤ d_max (printed 0.8)",
            low=0.0,
            high=1.0,
            closed=True,
            slider=(0.0, 0.3, 0.01),
        ),
        Param("omega0", printed["omega0"], "reference speed ω0 [rad/s]", low=0.0, slider=(0.05, 0.3, 0.01)),
        Param(
            "x_wall",
            walls[0],
            "workspace |x| ≤ x_wall [m]",
            low=0.0,
            slider=(1.1, 3.0, 0.1) if walls[0] < 10 else None,
        ),
        Param("y_wall", walls[1], "workspace |y| ≤ y_wall [m]", low=0.0, slider=(1.05, 2.0, 0.05)),
        Param("pose0", pose0, "initial pose (x, y, θ) [m, m, rad] (certified start near the reference)"),
        Param("kappa", 0.05, "reaching margin κ of (110)", low=0.0, slider=(0.01, 0.5, 0.01)),
        Param("gamma", printed["gamma"], "γ of (114a) (decay rate)", low=0.0),
        Param("eps", 0.01, "ε of the continuous ISM (116)", low=0.0),
        Param("u0_share", (0.3, 0.3), "share of τ̄_i given to u0 (the rest to u_I)", low=0.0, high=1.0),
        Param(
            "e1_cap", math.pi / 2, "largest |e1| bound ē1 used for the vertices (< π)", low=0.0, high=math.pi
        ),
        Param("through_e0", False, "impose e(0) ∈ ℰ(R) in the LMIs (otherwise only checked)"),
        Param(
            "slip",
            "thesis",
            "applied slips: printed d1, d2 or ±d_max square waves",
            choices=("thesis", "extreme"),
        ),
        Param("gains", "design", "simulate the solved K or the printed K", choices=("design", "printed")),
        Param("form", "valid", "LMI form", choices=("valid", "thesis"), toggle=True),
        Param(
            "controller",
            "ism",
            "controller simulated: the certified (109), the boundary layer (116) (not certified) or u0 alone",
            choices=MODES,
        ),
        Param("t_final", 45.0, "simulated time [s]", low=0.0, high=600.0),
        Param("dt", 1e-3, "Euler step [s] (the QBot2's 1 kHz)", low=0.0, high=0.02),
    )
