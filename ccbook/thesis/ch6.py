"""Chapter 6 as printed: Table 1, the data of section 6.4 and the printed designs per axis.

Plain data with the thesis's equation and table numbers; the model that uses them is
:mod:`ccbook.sim.plants._omr`, the design :mod:`ccbook.cases.omr`. Axes: ``"xy"`` is the shared design of the
subsystems z̄1 = (x, ẋ) and z̄2 = (y, ẏ) of (93); ``"theta"`` is z̄3 = (θ, θ̇).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "TABLE1",
    "table1",
    "STATE_BOUNDS",
    "FACES",
    "Z0",
    "REFERENCE",
    "PERTURBATION",
    "DESIGN",
    "PRINTED",
]

#: Table 1, parameters of the OMR: symbol → (value, unit, meaning).
TABLE1 = {
    "m1": (1.99, "kg", "mass of the body"),
    "m2": (0.29, "kg", "mass of each wheel"),
    "r": (0.05, "m", "wheel radius"),
    "L": (0.11, "m", "distance from the centre of the robot to the wheels"),
    "ka": (0.0134, "N m/A", "torque constant"),
    "kv": (0.0001, "N m s/rad", "viscous friction of the motor"),
    "re": (64.0, "-", "gear ratio"),
    "I1": (6.08e-2, "kg m²", "inertia of the body"),
    "I2": (3.24e-4, "kg m²", "inertia of the wheels over the motor shaft"),
    "I3": (4.69e-4, "kg m²", "inertia of the wheels perpendicular to the shaft"),
    "Jm": (5.70e-7, "kg m²", "inertia of the motor shaft"),
    "kb": (0.0133e-3, "V s/rad", "back electromotive force constant (printed ×10⁻³)"),
    "Ra": (1.9, "Ω", "armature resistance"),
}


def table1() -> dict[str, float]:
    """Table 1 as ``symbol → value`` (the keyword arguments of :class:`ccbook.sim.plants._omr.OmrModel`)."""
    return {key: value for key, (value, _, _) in TABLE1.items()}


#: Section 6.4: x, y ∈ [−1.8, 1.8] m, ẋ, ẏ ∈ [−3, 3] m/s, θ̇ ∈ [−3π, 3π] rad/s, θ ∈ (−π, π) rad.
STATE_BOUNDS = {"x_max": 1.8, "v_max": 3.0, "theta_max": math.pi, "omega_max": 3.0 * math.pi}

#: The printed faces b̄1…b̄8 of (95) in z = (q, q̇, x_r) (no face on x_r).
FACES = {
    "xy": np.array([[10 / 18, 0, 0], [-10 / 18, 0, 0], [0, 1 / 3, 0], [0, -1 / 3, 0]]),
    "theta": np.array(
        [[1 / math.pi, 0, 0], [-1 / math.pi, 0, 0], [0, 1 / (3 * math.pi), 0], [0, -1 / (3 * math.pi), 0]]
    ),
}

#: Initial conditions: z̄1(0) = (1, 0), z̄2(0) = (1, 0), z̄3(0) = (2.2, 0), x_r(0) = 0.
Z0 = {"x": (1.0, 0.0, 0.0), "y": (1.0, 0.0, 0.0), "theta": (2.2, 0.0, 0.0)}

#: r1 = 0.3[1 − (1 + tanh(ωt − ϕ)) + (1 + tanh(ωt − 3ϕ)) − (1 + tanh(ωt − 6ϕ))],
#: r2 = r3 = 0.3[1 − (1 + tanh(ωt − 2ϕ)) + (1 + tanh(ωt − 4ϕ))]: the signed steps (sign, k) of
#: each term ±(1 + tanh(ωt − kϕ)), with ω = 20, ϕ = 200.
REFERENCE = {
    "amplitude": 0.3,
    "omega": 20.0,
    "phi": 200.0,
    "steps": {"x": ((-1, 1), (1, 3), (-1, 6)), "y": ((-1, 2), (1, 4)), "theta": ((-1, 2), (1, 4))},
}

#: w1 = 1 + sin 2t, w2 = 1 − cos 3t, w3 = 2 + sin t as (bias, amplitude, frequency, phase):
#: w = bias + amplitude·sin(frequency·t + phase).
PERTURBATION = {
    "x": (1.0, 1.0, 2.0, 0.0),
    "y": (1.0, -1.0, 3.0, math.pi / 2),
    "theta": (2.0, 1.0, 1.0, 0.0),
}

#: The design data of section 6.4: α, τ_max, the fixed τ_Imax and τ_Lmax = τ_max − τ_Imax.
DESIGN = {
    "xy": {"alpha": 60.0, "tau_max": 314.0362, "tau_Imax": 188.4217, "tau_Lmax": 125.6145},
    "theta": {"alpha": 1.0, "tau_max": 48.8526, "tau_Imax": 19.5410, "tau_Lmax": 29.3115},
}

#: The printed solutions of Lemma 5 per axis (R1 = R2, P1 = P2, K1 = K2; R3, P3, K3).
PRINTED = {
    "xy": {
        "R": np.array([[3.9072, 0.6700, -4.4833], [0.6700, 0.2432, -0.6121], [-4.4833, -0.6121, 6.5782]]),
        "P": np.array([[7.2234, 1.5115, -7.9554], [1.5115, 0.5529, -1.3753], [-7.9554, -1.3753, 10.9782]]),
        "K": np.array([[-158.9036, -1.2005, 143.4761]]),
        "gamma": 100.0,
        "delta": 0.0067,
    },
    "theta": {
        "R": np.array([[0.6677, 0.0477, -0.8342], [0.0477, 0.0153, -0.0455], [-0.8342, -0.0455, 1.3672]]),
        "P": np.array([[1.0837, 0.1031, -1.3235], [0.1031, 0.0350, -0.0960], [-1.3235, -0.0960, 2.1143]]),
        "K": np.array([[-18.9529, -0.2783, 16.6608]]),
        "gamma": 100.0,
        "delta": 0.0079,
    },
}
