"""The unicycle tracking law (106) of chapter 7 for many runs at once (the falsification harness).

The same law as :class:`ccbook.methods.ism.unit_vector.TrackingIsm`, on arrays: the state of run i is
the row X[i] = (e1, e2, e3, x, y, θ, t) (errors first, then the pose and the time), every run sees the
same reference at the harness's time t, and the integral of (107) is accumulated by explicit Euler
with the actual time between calls, so the law follows any step the harness refines to.
"""

from __future__ import annotations

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.methods.ism.unit_vector import MODES, UnitVectorGain
from ccbook.validation import as_matrix, as_positive

__all__ = ["BatchTrackingIsm"]


class BatchTrackingIsm:
    """τ = σ(Ke) + u_I, sent as (v, ω) = (v_d cos e1 − τ2, ω_d − τ1), for X of shape (runs, ≥ 3).

    Parameters
    ----------
    reference : ccbook.sim.unicycle.Reference
    K : array_like, shape (2, 3)
    A0 : array_like, shape (3, 3)
    u0max : array_like, shape (2,)
    gain : UnitVectorGain
    mode : {"ism-continuous", "ism", "linear"}
    eps : float
        ε of (116).
    """

    updated = None

    def __init__(self, reference, K, A0, *, u0max, gain: UnitVectorGain, mode="ism", eps=0.01):
        if mode not in MODES:
            raise InvalidInput("mode", mode, "must be one of " + ", ".join(MODES))
        self.reference, self.gain, self.mode = reference, gain, mode
        self.Kt = as_matrix("K", K, (2, 3)).T
        self.GA0t = as_matrix("A0", A0, (3, 3))[:2].T
        self.u0max = np.asarray(u0max, dtype=float).reshape(2)
        self.eps = as_positive("eps", eps)

    def reset(self, X0) -> None:
        """Remember e(0) of every run; clear the integrals of (107)."""
        self.e0 = np.asarray(X0, float)[:, :3].copy()
        self.integral = np.zeros((self.e0.shape[0], 2))
        self.rate = np.zeros_like(self.integral)
        self.t_prev = None

    def __call__(self, t: float, X) -> np.ndarray:
        """U = (v, ω) per run, shape (runs, 2)."""
        _, _, _, v_d, om_d = self.reference(t)
        e = X[:, :3]
        lin = e @ self.Kt
        if self.mode == "linear":
            tau = lin
        else:
            if self.t_prev is not None:
                self.integral += (t - self.t_prev) * self.rate
            self.t_prev = t
            u0 = np.clip(lin, -self.u0max, self.u0max)
            s = e[:, :2] - self.e0[:, :2] - self.integral
            self.rate = e @ self.GA0t + u0
            g = self.gain
            zeta = g.kappa + g.f_max + g.a_max * np.linalg.norm(e, axis=1)
            norm = np.linalg.norm(s, axis=1)
            if self.mode == "ism":
                scale = np.where(norm > 0, -zeta / np.where(norm > 0, norm, 1.0), 0.0)
            else:
                scale = -zeta / (norm + self.eps)
            tau = u0 + scale[:, None] * s
        return np.column_stack([v_d * np.cos(e[:, 0]) - tau[:, 1], om_d - tau[:, 0]])
