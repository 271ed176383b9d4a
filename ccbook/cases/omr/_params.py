"""The parameters of case ``omr`` (chapter 6): constraints (92), design per axis group, references, run.

The Coriolis bound k·v_c·ω_c of the xy design (:mod:`ccbook.cases.omr._hypotheses`), the reading of
its coefficient k (``coriolis``: (90)'s 2·a2 or (91)'s a2, the plant follows the same) and the
references of section 6.4 are parameters too.
"""

from __future__ import annotations

import numpy as np

from ccbook.cases._param import Param
from ccbook.thesis import ch6

__all__ = ["PARAMS"]

_PI = float(np.pi)
#: α of (19) for x and y: Lemma 4 needs only α > 0 and α does not enter the LMIs (23), so it does not
#: change ℰ(R) or K. With (90)'s Coriolis coefficient 2·a2 the printed α = 60 leaves no room in (20)
#: (ρ reaches 244.7 > τ_Imax = 188.4); α ≤ 3.7 fits, and 1 (the θ axis's printed α) is used.
ALPHA_XY = 1.0

PARAMS = (
    Param("x_max", 1.8, "workspace |x|, |y| ≤ x_max [m] (92)", low=0.0, slider=(0.8, 3.0, 0.05)),
    Param("v_max", 3.0, "|ẋ|, |ẏ| ≤ v_max [m/s] (92)", low=0.0, slider=(0.5, 6.0, 0.1)),
    Param("theta_max", _PI, "|θ| ≤ θ_max [rad] (92)", low=0.0),
    Param("omega_max", 3 * _PI, "|θ̇| ≤ ω_max [rad/s] (92)", low=0.0, slider=(2.0, 20.0, 0.1)),
    Param("xr_max", 5.0, "|x_r| ≤ xr_max (a face the thesis does not print)", low=0.0),
    Param(
        "coriolis",
        "eq90",
        "Coriolis coefficient k of the plant and of the bound k·v_c·ω_c: 2·a2 of (90), or a2 of (91)",
        choices=("eq90", "eq91"),
    ),
    Param("v_c", 3.0, "|q̇| behind the Coriolis bound k·v_c·ω_c [m/s]", low=0.0, slider=(0.5, 6.0, 0.1)),
    Param("omega_c", 3 * _PI, "|θ̇| behind the Coriolis bound [rad/s]", low=0.0, closed=True),
    Param("w_bar_xy", 2.0, "bound of |w1|, |w2| [N]; the Coriolis bound is added", low=0.0, closed=True),
    Param("w_bar_theta", 3.0, "design bound of |w3| [N m]", low=0.0, closed=True),
    Param("w_scale", 1.0, "applied w = w_scale·(w1, w2, w3)", low=0.0, closed=True, slider=(0.0, 2.0, 0.05)),
    Param(
        "delta_I",
        0.05,
        "damping uncertainty δ_I (93)",
        low=0.0,
        closed=True,
        high=1.0,
        slider=(0.0, 0.1, 0.005),
    ),
    Param(
        "alpha_xy",
        ALPHA_XY,
        "α of (19), x and y (printed 60: (20) then fails with (90)'s coefficient)",
        low=0.0,
    ),
    Param("alpha_theta", ch6.DESIGN["theta"]["alpha"], "α of (19), θ", low=0.0),
    # below 1e4, as u_max elsewhere: the LMIs stay well scaled (1e5 fails the numpy re-check by 1e-6)
    Param("tau_max_xy", ch6.DESIGN["xy"]["tau_max"], "|τ1|, |τ2| ≤ τ_max [N]", low=0.0, high=1e4),
    Param("tau_max_theta", ch6.DESIGN["theta"]["tau_max"], "|τ3| ≤ τ_max [N m]", low=0.0, high=1e4),
    Param("tau_Imax_xy", ch6.DESIGN["xy"]["tau_Imax"], "τ_Imax of the ISM part, x and y", low=0.0),
    Param("tau_Imax_theta", ch6.DESIGN["theta"]["tau_Imax"], "τ_Imax of the ISM part, θ", low=0.0),
    Param("split", "fixed", "τ_Imax as printed, or the a-priori split", choices=("fixed", "corrected")),
    Param("gamma", 3.0, "γ of (23a) (the thesis prints 100)", low=0.0, slider=(0.3, 10.0, 0.1)),
    Param("ref_amp", ch6.REFERENCE["amplitude"], "amplitude A of r1, r2, r3 [m, rad]"),
    Param("ref_omega", ch6.REFERENCE["omega"], "ω of the tanh steps", low=0.0, slider=(1.0, 40.0, 1.0)),
    Param("ref_phi", ch6.REFERENCE["phi"], "ϕ of the tanh steps (step k at kϕ/ω)", low=0.0, closed=True),
    Param("z0", (1.0, 1.0, 2.2), "initial (x, y, θ); velocities and x_r start at 0"),
    Param("form", "valid", "LMI form", choices=("valid", "thesis"), toggle=True),
    Param("controller", "ism", "controller simulated", choices=("ism", "ism-continuous", "linear")),
    Param("tau", 0.02, "τ of the continuous ISM (25)", low=0.0),
    Param("t_final", 70.0, "simulated time [s] (the last step of r1 is at 6ϕ/ω = 60 s)", low=0.0),
    Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.01),
)
