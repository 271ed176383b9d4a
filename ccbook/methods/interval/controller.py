"""The IP-based sampled controller of chapter 4 and its switched law (36).

The controller **does not measure the state**. It runs the sampled predictor (35) from the initial
interval ẑ_0 = (x̲_0, x̄_0), chooses u_k at t_k = k h from ẑ_k alone, and ignores the x the
simulation engine passes to it. Between samples it integrates the continuous predictor (31) with
the engine's step, restarted from ẑ_k at every t_k; that is the interval [x̲(t), x̄(t)] it reports
at every step (signals ``x_lo<i>``, ``x_hi<i>``), so the inclusion x̲ ≤ x ≤ x̄ can be checked at
every step of a run.

Why that interval contains x: on [t_k, t_{k+1}) the engine's Euler step of the plant and the Euler step of
(31) are compared entrywise (I + dt A0 ≥ 0 and the bounds of Lemma 1), so x(t) stays in the interval while
x(t_k) ∈ [ẑ_k] and x stays in the box of the polytopic description; at t_{k+1} the restarted interval lies
inside [ẑ_{k+1}] by the bound φ̄_k (:mod:`ccbook.methods.interval.predictor`). The controller records the
largest excess of the former over the latter (``sample_gap``, ≤ 0 when the bound holds).
"""

from __future__ import annotations

import time

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design
from ccbook.methods.interval.mpc import IntervalMPC
from ccbook.methods.interval.predictor import SampledPredictor
from ccbook.sim.controllers import next_instant

__all__ = ["IntervalPredictorController", "feedback_law", "MODES"]

MODES = ("switched", "mpc", "feedback")
LOG_KEYS = ("t", "z", "u", "mode", "level", "mpc_ms", "mpc_status", "mpc_state_slack", "sample_gap")


def feedback_law(design: Design, sampled: SampledPredictor, z, *, iterations: int = 4) -> np.ndarray:
    """û of (37): K0 ẑ + K1 ẑ⁺ + K2 ẑ⁻ + S1 d_k, shape (p,).

    d_k = δ_k + φ̄_k depends on u_k through the velocity c_k, so (37) is an equation in u_k; the map
    u ↦ base + S1 d(ẑ, u) is a contraction with factor ‖S1‖ ‖Φ*ℬ‖ (about 1e-3 here), and a few
    fixed-point iterations solve it to rounding.
    """
    z = np.asarray(z, dtype=float)
    m = design.matrices
    base = m["K0"] @ z + m["K1"] @ np.maximum(z, 0.0) + m["K2"] @ np.maximum(-z, 0.0)
    u = base + m["S1"] @ sampled.delta_k
    for _ in range(iterations):
        u = base + m["S1"] @ sampled.d(z, u)
    return u


class IntervalPredictorController:
    """The controller of Theorem 2 for the simulation engine (protocol of :mod:`ccbook.sim.controllers`).

    Parameters
    ----------
    sampled : SampledPredictor
        The predictor (35) (h, disturbance bounds, u_max).
    z0 : array_like, shape (2n,)
        The initial interval (x̲_0, x̄_0) of Assumption 4.
    mode : {"switched", "mpc", "feedback"}
        (36): the MPC outside ℛ and (37) inside; the MPC always; (37) always (saturated to u_max).
    design : Design
        Lemma 6: gains and ℛ (matrices ``K0``…``S1``, ``X1``, scalar ``rho``).
    mpc : IntervalMPC, optional
        Required for the modes that use the MPC; configured here with ``sampled`` and ℛ.

    Attributes
    ----------
    log : dict of lists
        Per sample: ``t``, ``z`` (ẑ_k), ``u``, ``mode`` (1 feedback, 0 MPC), ``level`` (V(ẑ_k)/ρ),
        ``mpc_ms``, ``mpc_status``, ``mpc_state_slack`` (how far the MPC's true predicted intervals
        leave 𝒳, 0 when constraint i) holds), ``sample_gap``.
    """

    def __init__(
        self, sampled: SampledPredictor, z0, mode: str, *, design: Design, mpc: IntervalMPC | None = None
    ):
        if mode not in MODES:
            raise InvalidInput("mode", mode, "must be one of " + ", ".join(MODES))
        n2 = 2 * sampled.n
        z0 = np.asarray(z0, dtype=float)
        if z0.shape != (n2,) or not np.all(np.isfinite(z0)):
            raise InvalidInput("z0", z0, f"must be a finite vector of length {n2}")
        if np.any(z0[: sampled.n] > z0[sampled.n :]):
            raise InvalidInput("z0", z0, "needs x_lo ≤ x_hi elementwise")
        if mode != "feedback" and mpc is None:
            raise InvalidInput("mpc", mpc, f"mode {mode!r} needs an IntervalMPC")
        self.sampled, self.z0, self.mode, self.design, self.mpc = sampled, z0, mode, design, mpc
        self.P = design.matrices["P"]
        self.rho = design.scalars["rho"]
        if mpc is not None:
            mpc.configure(sampled, design.matrices["X1"], self.rho)
        self._rhs = sampled.ip.float_rhs()
        self._names = [f"x_lo{i + 1}" for i in range(sampled.n)] + [f"x_hi{i + 1}" for i in range(sampled.n)]
        self.reset()

    @property
    def h(self) -> float:
        """The sampling period (the engine bounds t_final / h before it starts)."""
        return self.sampled.h

    def reset(self) -> None:
        """Restart from ẑ_0 at t = 0."""
        self._next_t = 0.0
        self._t_prev = None
        self._z_next = self.z0.copy()
        self._zc = tuple(float(v) for v in self.z0)
        self._u: tuple[float, ...] = ()
        self._plan = None
        self._mode = 0.0
        self.updated = False
        self.log = {k: [] for k in LOG_KEYS}
        self.signals = self._signals()

    def _signals(self) -> dict:
        out = dict(zip(self._names, self._zc))
        out["mode"] = self._mode
        return out

    def __call__(self, t: float, x: tuple[float, ...]) -> tuple[float, ...]:
        """u(t); x is ignored (the scheme does not measure the state)."""
        if self._t_prev is not None:
            dt = t - self._t_prev
            self._zc = tuple([a + dt * b for a, b in zip(self._zc, self._rhs(self._zc, self._u))])
        self._t_prev = t
        h = self.sampled.h
        if t >= self._next_t - 1e-9 * h:
            self._sample(t)
            self._next_t = next_instant(t, h)
            self.updated = True
        else:
            self.updated = False
        self.signals = self._signals()
        return self._u

    def _sample(self, t: float) -> None:
        z = self._z_next
        n = self.sampled.n
        zc = np.array(self._zc)
        gap = max(float(np.max(z[:n] - zc[:n])), float(np.max(zc[n:] - z[n:]))) if self.log["t"] else 0.0
        level = float(z @ self.P @ z) / self.rho
        use_feedback = self.mode == "feedback" or (self.mode == "switched" and level <= 1.0)
        spent, status, slack = 0.0, "", 0.0
        if use_feedback:
            u = np.clip(feedback_law(self.design, self.sampled, z), -self.sampled.u_max, self.sampled.u_max)
            self._plan = None
        else:
            guess = None if self._plan is None else np.vstack([self._plan[1:], self._plan[-1:]])
            start = time.perf_counter()
            step = self.mpc.solve(z, guess)
            spent, status, slack = time.perf_counter() - start, step.status, step.state_slack
            u, self._plan = step.u[0], step.u
        self._mode = 1.0 if use_feedback else 0.0
        self._u = tuple(float(v) for v in u)
        self._z_next = self.sampled.step(z, u)
        self._zc = tuple(float(v) for v in z)
        for key, val in zip(
            LOG_KEYS, (t, z, np.array(u), self._mode, level, 1e3 * spent, status, slack, gap)
        ):
            self.log[key].append(val)
