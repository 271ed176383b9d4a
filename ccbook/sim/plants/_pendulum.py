"""The perturbed pendulum (26) of chapter 3 with the integral state of (12)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_positive, as_scalar, as_vector
from ccbook.sim._kernels import KernelPlant, kernel

__all__ = ["Pendulum", "PendulumModel", "pendulum_rhs"]


@kernel
def pendulum_rhs(plant, t, x, u, w, dx):
    """(26) with the integral state: ż = (x2 + d1 w, σ(u)/J − (c + δ_p) sin x1 + d2 w, r − x1), z = ``x``."""
    x1 = x[0]
    m = plant.u_max
    v = u[0]
    us = m if v > m else (-m if v < -m else v)
    dx[0] = x[1] + plant.d1 * w[0]
    dx[1] = us / plant.J - (plant.c + plant.delta_p) * math.sin(x1) + plant.d2 * w[0]
    dx[2] = plant.r - x1


class PendulumModel(NamedTuple):
    """The numbers of :class:`Pendulum`: J, c = mgl/(2J), δ_p, D = (d1, d2), r and u_max."""

    J: float
    c: float
    delta_p: float
    d1: float
    d2: float
    r: float
    u_max: float
    rhs = pendulum_rhs


class Pendulum(KernelPlant):
    """The pendulum (26) with the integral state x_r of (12): z = (x1, x2, x_r).

    ẋ1 = x2 + d1 w,  ẋ2 = σ(u)/J − (mgl/(2J) + δ_p) sin x1 + d2 w,  ẋ_r = r − x1.

    Parameters
    ----------
    m, l, J, g : float
        Mass [kg], length [m], inertia [kg m²], gravity [m/s²] (section 3.4: 1, 0.707, 0.5, 9.815).
    delta_p : float
        The parameter uncertainty δ_p [1/s²] (10 % is 0.1734).
    r : float
        Reference for x1 [rad].
    u_max : float
        Actuator limit of σ.
    D : (float, float)
        Where w enters: (0, 1) as in (26b), matched; a non-zero first entry makes it unmatched.
    """

    n, p, q = 3, 1, 1

    def __init__(self, m=1.0, l=0.707, J=0.5, *, g=9.815, delta_p=0.1734, r=0.0, u_max=6.0, D=(0.0, 1.0)):  # noqa: E741
        self.m, self.l, self.J, self.g, self.u_max = (
            as_positive(name, value)
            for name, value in (("m", m), ("l", l), ("J", J), ("g", g), ("u_max", u_max))
        )
        self.delta_p, self.r = as_scalar("delta_p", delta_p), as_scalar("r", r)
        self.d1, self.d2 = (float(v) for v in as_vector("D", D, 2))
        self.c = self.m * self.g * self.l / (2.0 * self.J)
        self.kernel = PendulumModel(self.J, self.c, self.delta_p, self.d1, self.d2, self.r, self.u_max)

    def linearization(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A, B, C of section 3.4 (the linearization at the upright equilibrium, without δ_p).

        Returns
        -------
        (ndarray, ndarray, ndarray)
            A (2, 2), B (2, 1), C (1, 2).
        """
        A = np.array([[0.0, 1.0], [-self.c, 0.0]])
        return A, np.array([[0.0], [1.0 / self.J]]), np.array([[1.0, 0.0]])
