"""The nonlinear examples of sections 4.4 and 5.4, one plant with two settings of (c12, c21).

ẋ₁ = −x₁ + (1 + c12 x₁)x₂ + w, ẋ₂ = (c21 x₁ − 1)x₂ + u + w; section 5.4's also has its polytopic description.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ccbook._validation import as_scalar, as_vector
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelPlant, kernel

__all__ = [
    "BilinearPlant",
    "BilinearModel",
    "bilinear_rhs",
    "IpExamplePlant",
    "EtExamplePlant",
    "et_example_lpv",
]


@kernel
def bilinear_rhs(plant, t, x, u, w, dx):
    """ẋ₁ = −x₁ + (1 + c12 x₁) x₂ + w,  ẋ₂ = (c21 x₁ − 1) x₂ + u + w, into ``dx``."""
    x1, x2 = x[0], x[1]
    dx[0] = -x1 + (1.0 + plant.c12 * x1) * x2 + w[0]
    dx[1] = (plant.c21 * x1 - 1.0) * x2 + u[0] + w[0]


class BilinearModel(NamedTuple):
    """The numbers of :class:`BilinearPlant`: the coefficients c12 and c21."""

    c12: float
    c21: float
    rhs = bilinear_rhs


class BilinearPlant(KernelPlant):
    """ẋ₁ = −x₁ + (1 + c12 x₁) x₂ + w,  ẋ₂ = (c21 x₁ − 1) x₂ + u + w.

    The examples of section 4.4 (printed c12 = 0.01, c21 = 0.2) and section 5.4 (c12 = 1, c21 = 2).
    A0 = [[−1, 1], [0, −1]], B = (0, 1)ᵀ, D = (1, 1)ᵀ; n = 2, p = 1, q = 1. The input is applied as
    given (no actuator limit inside the plant), so a simulation shows whether a law respects u_max.

    Parameters
    ----------
    c12, c21 : float
        Coefficients of the products x₁x₂ in ẋ₁ and ẋ₂.
    """

    n, p, q = 2, 1, 1
    A0 = np.array([[-1.0, 1.0], [0.0, -1.0]])
    B = np.array([[0.0], [1.0]])
    D = np.array([[1.0], [1.0]])

    def __init__(self, c12: float, c21: float):
        self.c12 = as_scalar("c12", c12)
        self.c21 = as_scalar("c21", c21)
        self.kernel = BilinearModel(self.c12, self.c21)

    def field(self, x) -> np.ndarray:
        """The drift f(x) (u = w = 0) for x of shape (..., 2), vectorized."""
        x = np.asarray(x, dtype=float)
        x1, x2 = x[..., 0], x[..., 1]
        return np.stack([-x1 + (1.0 + self.c12 * x1) * x2, (self.c21 * x1 - 1.0) * x2], axis=-1)

    def scheduling(self, x_bar):
        """The factorization f(x) = (A0 + θ₁E₁₂ + θ₂E₂₁)x with θ₁ = c12 x₁, θ₂ = c21 x₂ on |x_i| ≤ x̄_i.

        Returns the two :class:`ccbook.core._lpv.Scheduling` terms for
        :func:`ccbook.core._lpv.polytopic_model`.
        """
        from ccbook.core._lpv import Scheduling, affine_range

        x_bar = np.asarray(x_bar, dtype=float)
        E12 = np.array([[0.0, 1.0], [0.0, 0.0]])
        E21 = np.array([[0.0, 0.0], [1.0, 0.0]])
        c12, c21 = self.c12, self.c21
        return [
            Scheduling(
                f"{c12:g} x1 at (1, 2)", E12, lambda x: c12 * x[..., 0], *affine_range([c12, 0.0], x_bar)
            ),
            Scheduling(
                f"{c21:g} x2 at (2, 1)", E21, lambda x: c21 * x[..., 1], *affine_range([0.0, c21], x_bar)
            ),
        ]


class IpExamplePlant(BilinearPlant):
    """Section 4.4 with c12 = 0.01 and, by default, c21 = 0.02.

    The thesis prints c21 = 0.2, but its printed vertices (±0.14 at (2, 1) on |x_i| < 7) follow from
    c21 = 0.02; chapter 4's notebook shows both readings and why the workbook uses 0.02.

    Parameters
    ----------
    c12, c21 : float
        The coefficients of x₁x₂ in ẋ₁ and ẋ₂ (:class:`BilinearPlant`).
    """

    def __init__(self, c12: float = 0.01, c21: float = 0.02):
        super().__init__(c12, c21)


class EtExamplePlant(BilinearPlant):
    """Section 5.4: c12 = 1, c21 = 2 (the printed A_j follow from this model on |x1| < 2, |x2| < 1)."""

    def __init__(self):
        super().__init__(1.0, 2.0)


def et_example_lpv(x_bar=(2.0, 1.0)):
    """The polytopic description f(x) = (A0 + Σ_j α_j(x) A_j) x of the section 5.4 plant on a box.

    Parameters
    ----------
    x_bar : array_like, shape (2,)
        Half-widths of the box |x_i| ≤ x̄_i on which the description holds (the thesis: (2, 1)).

    Returns
    -------
    ccbook.core._lpv.PolytopicModel
        Scheduling θ1 = x1 at entry (1, 2) and θ2 = 2 x2 at entry (2, 1): on the thesis's box the
        four vertices are the printed A_1 … A_4 (up to order).
    """
    from ccbook.core._lpv import polytopic_model

    x_bar = as_vector("x_bar", x_bar, 2)
    if np.any(x_bar <= 0):
        raise InvalidInput("x_bar", x_bar, "must be positive half-widths")
    return polytopic_model(BilinearPlant.A0, EtExamplePlant().scheduling(x_bar))
