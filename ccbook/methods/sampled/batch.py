"""The switched sampled law (68) with the trigger rule (73), vectorised over runs (:mod:`ccbook.sim.batch`).

The same decisions as :class:`ccbook.methods.sampled.trigger.SwitchedSampler` on arrays X of shape
(runs, n): outside ℰ(P) the held σ(K x(t_k)) is replaced by σ(Kx(t)) when (73) fires; inside ℰ(P)
û = K2 x(t_k) is sent every h̄; h_min counts from the last update of either law, and a change of mode
sends at the first instant h_min allows.
"""

from __future__ import annotations

import numpy as np

from ccbook.sim.batch import clip
from ccbook.validation import as_matrix, as_positive

__all__ = ["BatchSwitched"]


class BatchSwitched:
    """(68) for many runs at once.

    Parameters
    ----------
    K, K2 : array_like, shape (p, n)
        Lemma 7's gain (sent saturated) and Lemma 9's gain (sent as is).
    u_max : array_like, shape (p,)
    R, B : arrays (n, n), (n, p)
        For the rule (73): W(u) = xᵀRBσ(u)/(1 − xᵀRx).
    rho : float
        ρ of (73).
    P : array_like, shape (n, n)
        The switching set ℰ(P).
    h_min, h_bar : float
    """

    def __init__(self, K, K2, u_max, *, R, B, rho, P, h_min, h_bar):
        self.K = as_matrix("K", K)
        p, n = self.K.shape
        self.K2 = as_matrix("K2", K2, (p, n))
        self.u_max = np.broadcast_to(np.asarray(u_max, dtype=float), (p,))
        self.R, self.P = as_matrix("R", R, (n, n)), as_matrix("P", P, (n, n))
        self.RB = self.R @ as_matrix("B", B, (n, p))
        self.rho = as_positive("rho", rho)
        self.h_min = as_positive("h_min", h_min) * (1.0 - 1e-9)
        self.h_bar = as_positive("h_bar", h_bar) * (1.0 - 1e-9)
        self.updated = None

    def reset(self, X0: np.ndarray) -> None:
        """Nothing held: every run sends at its first call."""
        runs = X0.shape[0]
        self._held = np.zeros((runs, self.K.shape[0]))
        self._last = np.full(runs, -np.inf)
        self._mode = np.full(runs, -1.0)

    def __call__(self, t: float, X: np.ndarray) -> np.ndarray:
        """U of shape (runs, p); ``updated`` marks the runs that sent."""
        since = t - self._last
        inside = np.einsum("ij,jk,ik->i", X, self.P, X) <= 1.0
        mode = inside.astype(float)
        gap = 1.0 - np.einsum("ij,jk,ik->i", X, self.R, X)
        gap = np.where(gap == 0.0, 1e-300, gap)
        s = X @ self.RB
        now = clip(X @ self.K.T, self.u_max)
        held = np.sum(s * clip(self._held, self.u_max), axis=1) / gap
        fires = held > self.rho * np.sum(s * now, axis=1) / gap
        due = np.where(inside, since >= self.h_bar, fires)
        send = (since >= self.h_min) & ((mode != self._mode) | due)
        if send.any():
            new = np.where(inside[:, None], X @ self.K2.T, now)
            self._held[send] = new[send]
            self._last[send] = t
            self._mode[send] = mode[send]
        self.updated = send
        return self._held
