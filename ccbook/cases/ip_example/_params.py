"""The parameters of case ``ip-example`` (chapter 4): model, predictor, design forms, MPC, simulation."""

from __future__ import annotations

from ccbook.cases._base import Param

__all__ = ["PARAMS"]

# Explore sliders: α and μ only matter in Lemma 6's forms (the certified form has neither), γ only in the
# printed form; α's step is fine because Lemma 6's feasible window in α is narrow at the thesis's h.
_LEMMA6, _THESIS = ("form", ("dissipation", "thesis")), ("form", ("thesis",))

PARAMS = (
    Param("h", 0.2, "sampling period [s] (a multiple of dt)", low=0.0, slider=(0.05, 0.5, 0.05)),
    Param("u_max", 3.5, "input bound |u| ≤ u_max", low=0.0, high=1e3, slider=(1.0, 6.0, 0.25)),
    Param("w_lo", -0.15, "lower disturbance bound w̲ the predictor assumes", slider=(-0.5, 0.0, 0.01)),
    Param("w_hi", 0.25, "upper disturbance bound w̄ the predictor assumes", slider=(0.0, 0.5, 0.05)),
    Param(
        "alpha",
        0.0275,
        "decrease rate α of (38): in (0, 1) for the dissipation form",
        low=0.0,
        slider=(0.005, 0.1, 0.0025),
        active_when=_LEMMA6,
    ),
    Param(
        "r0_bound",
        40.0,
        "μ of R̃0 ⪯ μX1 (a tuning constant, forms dissipation and thesis)",
        low=0.0,
        slider=(5.0, 320.0, 5.0),
        active_when=_LEMMA6,
    ),
    Param(
        "gamma",
        100.0,
        "γ of the printed (38a) (form thesis only)",
        low=0.0,
        slider=(1.0, 200.0, 1.0),
        active_when=_THESIS,
    ),
    Param("N", 10, "MPC horizon", low=1.0, closed=True, high=41.0, slider=(1, 20, 1)),
    Param(
        "form",
        "valid",
        "valid: certified per-piece invariance; dissipation: Lemma 6 (workbook); thesis: printed (38)",
        choices=("valid", "dissipation", "thesis"),
        toggle=True,
    ),
    Param(
        "tuning",
        "fixed",
        "fixed (alpha, r0_bound) or the best of a grid (forms dissipation and thesis)",
        choices=("fixed", "grid"),
        toggle=True,
        active_when=_LEMMA6,
    ),
    Param("W", 1.0, "terminal weight W = W·I", low=0.0),
    Param("H", 1e3, "stage weight H = H·I", low=0.0),
    Param("M", 1e-4, "input weight M", low=0.0),
    Param("x0", (5.0, 5.0), "true initial state (not known to the controller)"),
    Param("z0", (3.2, 3.2, 6.8, 6.9), "initial interval (x̲1, x̲2, x̄1, x̄2); must contain x0"),
    Param(
        "x_bar",
        (7.0, 7.0),
        "state constraints |x_i| < x̄_i (also the box of the LPV description)",
        low=1e-3,
        closed=True,
        high=1e3,
    ),
    Param("c12", 0.01, "coefficient of x1·x2 in ẋ1"),
    Param("c21", 0.02, "coefficient of x1·x2 in ẋ2 (the thesis prints 0.2; its A_j need 0.02)"),
    Param("w_amp", 0.2, "true disturbance w = w_amp sin(w_omega t) + w_bias"),
    Param("w_omega", 3.0, "angular frequency of w [rad/s]", low=0.0),
    Param("w_bias", 0.05, "bias of w"),
    Param("t_final", 10.0, "simulated time [s]", low=0.0),
    Param("dt", 1e-3, "Euler step [s]", low=0.0, high=0.01),
)
