"""The controller (14) vectorised over runs, for the falsification harness (:mod:`ccbook.sim.batch`).

The same law as :class:`ccbook.methods.ism.law.IsmController` (``mode="ism"`` or
``"ism-continuous"``), on arrays Z of shape (runs, N): u = σ_{u0max}(Kz) + u_I with
u_I = −ρ(z) sign(s) (18) (or −ρ s/(|s| + τ), (25)), s = G(z − z(0)) − ∫ G(Āz + B̄σ(u0) + Fr) (16),
the integral accumulated by explicit Euler once per call with the step ``dt``.
"""

from __future__ import annotations

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.methods.ism.law import IsmGain
from ccbook.validation import as_matrix, as_positive

__all__ = ["BatchIsm"]


class BatchIsm:
    """u = σ(Kz) + u_I for many runs at once (one input channel, as in chapter 3).

    Parameters
    ----------
    K, G : array_like, shape (1, N)
    Abar, Bbar, F : arrays of (12)
    r, u0max : float
    gain : IsmGain
    dt : float
        Step of the Euler integral in (16) (the call period).
    mode : {"ism", "ism-continuous"}
    tau : float
    """

    def __init__(self, K, G, Abar, *, Bbar, F, r, u0max, gain: IsmGain, dt, mode="ism", tau=0.02):
        if mode not in ("ism", "ism-continuous"):
            raise InvalidInput("mode", mode, "must be 'ism' or 'ism-continuous'")
        K = as_matrix("K", K, (1, None))
        G = as_matrix("G", G, (1, None))
        self.g = G[0]
        self.maps = np.column_stack([K[0], G[0], (G @ Abar)[0]])  # Z @ maps = (Kz, Gz, GĀz)
        self.gb = float((G @ Bbar)[0, 0])
        self.gfr = float((G @ F)[0, 0]) * float(r)
        self.u0max, self.gain, self.mode = as_positive("u0max", u0max), gain, mode
        self.dt, self.tau = as_positive("dt", dt), as_positive("tau", tau)
        self.sign = 1.0 if self.gb > 0 else -1.0
        self.updated = None

    def reset(self, Z0: np.ndarray) -> None:
        """Remember Gz(0) per run and clear the integrals."""
        self._gz0 = Z0 @ self.g
        self._integral = np.zeros(Z0.shape[0])

    def __call__(self, t: float, Z: np.ndarray) -> np.ndarray:
        """U of shape (runs, 1)."""
        v = Z @ self.maps
        u0 = np.clip(v[:, 0], -self.u0max, self.u0max)
        s = v[:, 1] - self._gz0 - self._integral
        self._integral += self.dt * (v[:, 2] + self.gb * u0 + self.gfr)
        g = self.gain
        rho = g.alpha + g.w_bar + g.c * np.sqrt(np.einsum("ij,ij->i", Z, Z))
        if self.mode == "ism":
            u_i = -rho * self.sign * np.sign(s)
        else:
            u_i = -rho * self.sign * s / (np.abs(s) + self.tau)
        return (u0 + u_i)[:, None]
