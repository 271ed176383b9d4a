"""The IP-based sampled controller of chapter 4 and its switched law (36).

The controller **does not measure the state**. It runs the sampled predictor (35) from the initial
interval ẑ_0 = (x̲_0, x̄_0), chooses u_k at t_k = k h from ẑ_k alone, and ignores the x the
simulation passes to it. Between samples it integrates the continuous predictor (31) with the run's
step, restarted from ẑ_k at every t_k; that is the interval [x̲(t), x̄(t)] it reports at every step
(signals ``x_lo<i>``, ``x_hi<i>``), so the inclusion x̲ ≤ x ≤ x̄ can be checked at every step of a run.
All of it is the kernel of :mod:`ccbook.methods.interval._law`, compiled in :func:`ccbook.simulate` and
in the falsification harness, run in plain Python when the engine steps this object.

The MPC of Problem 1 is a cvxpy solve, in Python. Because nothing the controller computes depends on
the run, its inputs are computed ahead (:meth:`IntervalPredictorController.prepare`, which
:func:`ccbook.simulate` calls before a compiled run): the law is stepped alone, sample by sample in
Python (the MPC solved where it is due) and compiled in between (the interval only), which also fills
the sample log; the run then replays the MPC's inputs. Stepped by the engine call by call, the object
solves the MPC as the calls reach its samples. The inputs are kept across :meth:`reset` (a run from the
same ẑ_0 needs the same ones).

Why the interval contains x: on [t_k, t_{k+1}) the engine's Euler step of the plant and the Euler step of
(31) are compared entrywise (I + dt A0 ≥ 0 and the bounds of Lemma 1), so x(t) stays in the interval while
x(t_k) ∈ [ẑ_k] and x stays in the box of the polytopic description; at t_{k+1} the restarted interval lies
inside [ẑ_{k+1}] by the bound φ̄_k (:mod:`ccbook.methods.interval._predictor`). The controller records the
largest excess of the former over the latter (``sample_gap``, ≤ 0 when the bound holds).
"""

from __future__ import annotations

import time

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.methods.interval._kernels import ITERATIONS, feedback_gains
from ccbook.methods.interval._law import (
    MODES,
    IntervalLaw,
    RestartLaw,
    advance,
    coming_sample,
    interval_step,
    needs_input,
    sample_record,
    signal_names,
    state_size,
)
from ccbook.methods.interval._mpc import IntervalMPC
from ccbook.methods.interval._predictor import SampledPredictor
from ccbook.sim._kernels import KernelLaw, python

__all__ = ["IntervalPredictorController", "RestartingLaw", "feedback_law", "MODES"]

LOG_KEYS = ("t", "z", "u", "mode", "level", "mpc_ms", "mpc_status", "mpc_state_slack", "sample_gap")


def feedback_law(design: Design, sampled: SampledPredictor, z, *, iterations: int = ITERATIONS) -> np.ndarray:
    """û of (37) in matrix form: K0 ẑ + K1 ẑ⁺ + K2 ẑ⁻ + S1 d_k, shape (p,).

    d_k = δ_k + φ̄_k depends on u_k through the velocity c_k, so (37) is an equation in u_k; the map
    u ↦ base + S1 d(ẑ, u) is a contraction with factor ‖S1‖ ‖Φ*ℬ‖ (about 1e-3 here), and a few
    fixed-point iterations solve it to rounding. The controller runs the kernel
    :func:`ccbook.methods.interval._kernels.feedback_input`; this is the numpy form for analysis.

    Parameters
    ----------
    design : Design
        A Lemma 6 design (its matrices K0, K1, K2, S1).
    sampled : SampledPredictor
        The sampled interval predictor of the design (Φ*, ℬ, the disturbance bounds).
    z : array_like, shape (n,)
        The predictor's estimate ẑ (K0 ẑ, its positive and negative parts in K1 ẑ⁺, K2 ẑ⁻).
    iterations : int
        The fixed-point iterations.

    Returns
    -------
    ndarray, shape (p,)
        û.
    """
    z = np.asarray(z, dtype=float)
    m = design.matrices
    base = m["K0"] @ z + m["K1"] @ np.maximum(z, 0.0) + m["K2"] @ np.maximum(-z, 0.0)
    u = base + m["S1"] @ sampled.delta_k
    for _ in range(iterations):
        u = base + m["S1"] @ sampled.d(z, u)
    return u


class IntervalPredictorController(KernelLaw):
    """The controller of Theorem 2 (the controller protocol of :mod:`ccbook.sim._controllers`).

    Parameters
    ----------
    sampled : SampledPredictor
        The predictor (35) (h, disturbance bounds, u_max).
    z0 : array_like, shape (2n,)
        The initial interval (x̲_0, x̄_0) of Assumption 4.
    mode : {"switched", "mpc", "feedback"}
        (36): the MPC outside ℛ and (37) inside; the MPC always; (37) always (saturated to u_max).
    design : Design
        Lemma 6: gains and ℛ (matrices ``K0``…``S1``, ``X1``, ``R``, scalar ``rho``).
    mpc : IntervalMPC, optional
        Required for the modes that use the MPC; configured here with ``sampled`` and ℛ.

    Attributes
    ----------
    kernel : IntervalLaw
        The law's numbers (:mod:`ccbook.methods.interval._law`); ``kernel.held`` the MPC inputs so far.
    log : dict of lists
        Per sample of the last run (or :meth:`prepare`): ``t``, ``z`` (ẑ_k), ``u``, ``mode`` (1
        feedback, 0 MPC), ``level`` (V(ẑ_k)/ρ), ``mpc_ms``, ``mpc_status``, ``mpc_state_slack`` (how far
        the MPC's true predicted intervals leave 𝒳, 0 when constraint i) holds), ``sample_gap``.
    """

    def __init__(
        self, sampled: SampledPredictor, z0, mode: str, *, design: Design, mpc: IntervalMPC | None = None
    ):
        if mode not in MODES:
            raise InvalidInput("mode", mode, "must be one of " + ", ".join(MODES))
        n, p = sampled.n, sampled.ip.p
        z0 = np.asarray(z0, dtype=float)
        if z0.shape != (2 * n,) or not np.all(np.isfinite(z0)):
            raise InvalidInput("z0", z0, f"must be a finite vector of length {2 * n}")
        if np.any(z0[:n] > z0[n:]):
            raise InvalidInput("z0", z0, "needs x_lo ≤ x_hi elementwise")
        if mode != "feedback" and mpc is None:
            raise InvalidInput("mpc", mpc, f"mode {mode!r} needs an IntervalMPC")
        self.sampled, self.z0, self.mode, self.design, self.mpc = sampled, z0, mode, design, mpc
        self.rho = design.scalars["rho"]
        if mpc is not None:
            mpc.configure(sampled, design.matrices["X1"], self.rho)
        self.p, self.state_size, self.signal_names = p, state_size(2 * n, p), signal_names(n, p)
        self.kernel = IntervalLaw(
            sampled.kernel,
            feedback_gains(design),
            np.ascontiguousarray(design.matrices["R"], dtype=float),
            np.ascontiguousarray(sampled.u_max, dtype=float),
            float(sampled.h),
            np.ascontiguousarray(z0),
            MODES.index(mode),
            np.full((0, p), np.nan),
        )
        self._solved: dict[int, tuple[float, str, float]] = {}
        self._plan, self._plan_k = None, -2
        self.reset()

    @property
    def h(self) -> float:
        """The sampling period (the engine bounds t_final / h before it starts)."""
        return self.sampled.h

    def reset(self) -> None:
        """Restart from ẑ_0 at t = 0 with an empty log (the MPC inputs computed so far are kept)."""
        super().reset()
        self.log = {k: [] for k in LOG_KEYS}

    def __call__(self, t: float, x: tuple[float, ...]) -> tuple[float, ...]:
        """u(t) in plain Python (the MPC solved when a sample needs it); x is ignored."""
        if python(needs_input)(self.kernel, self.state, float(t)):
            self._solve()
        u = super().__call__(t, x)
        if self.updated:
            self._record(t)
        return u

    def prepare(self, t_final: float, dt: float) -> None:
        """Compute every MPC input of a run of ``t_final`` with step ``dt`` and its sample log (module notes).

        The law is reset and stepped alone at t = j dt, as a run steps it: each sample in Python (the
        MPC solved if due), the steps between them compiled. The state is left at the end of the
        horizon; :meth:`reset` starts a run.
        """
        steps = int(round(t_final / dt))
        self._grow(int(t_final / self.h) + 2)
        self.reset()
        p = self.p
        x, u, sig = np.zeros(self.sampled.n), np.empty(p), np.empty(len(self.signal_names))
        j = 0
        while j < steps:
            t = j * dt
            if needs_input(self.kernel, self.state, t):
                self._solve()
            interval_step(self.kernel, self.state, t, x, u, sig)
            self._record(t)
            j = advance(self.kernel, self.state, j + 1, steps, dt)

    def restarting(self, step: float) -> RestartingLaw:
        """The law for a plant state that carries the interval (the falsification harness), step ``step``."""
        count = self.h / step
        if abs(count - round(count)) > 1e-9 * count:
            raise InvalidInput("dt", step, f"must divide h = {self.h:g}")
        return RestartingLaw(self)

    def _grow(self, rows: int) -> None:
        """``kernel.held`` with at least ``rows`` rows (the new ones NaN: not computed)."""
        held = self.kernel.held
        if rows > held.shape[0]:
            bigger = np.full((rows, self.p), np.nan)
            bigger[: held.shape[0]] = held
            self.kernel = self.kernel._replace(held=bigger)

    def _solve(self) -> None:
        """The MPC from the coming sample's ẑ_k (warm-started from the previous sample's plan)."""
        k, z = coming_sample(self.state, 2 * self.sampled.n)
        guess = np.vstack([self._plan[1:], self._plan[-1:]]) if self._plan_k == k - 1 else None
        begin = time.perf_counter()
        step = self.mpc.solve(z, guess)
        spent = time.perf_counter() - begin
        if k >= self.kernel.held.shape[0]:
            self._grow(max(k + 1, 2 * self.kernel.held.shape[0]))
        self.kernel.held[k] = step.u[0]
        self._solved[k] = (1e3 * spent, step.status, step.state_slack)
        self._plan, self._plan_k = step.u, k

    def _record(self, t: float) -> None:
        """Append the sample just taken to the log."""
        rec = sample_record(self.state, 2 * self.sampled.n, self.p)
        spent, status, slack = (
            self._solved.get(rec["k"], (0.0, "", 0.0)) if rec["mode"] == 0.0 else (0.0, "", 0.0)
        )
        values = (t, rec["z"], rec["u"], rec["mode"], rec["level"], spent, status, slack, rec["sample_gap"])
        for key, val in zip(LOG_KEYS, values):
            self.log[key].append(val)


class RestartingLaw(KernelLaw):
    """The law (36) of a prepared controller for the plant state X = (x, z, ẑ_R) of the harness.

    Its kernel :class:`~ccbook.methods.interval._law.RestartLaw` holds the controller's: its ``jump``
    restarts the interval z and ẑ_R at the samples; the MPC inputs are the controller's (from its z0).
    """

    def __init__(self, controller: IntervalPredictorController):
        self.p, self.state_size = controller.p, controller.state_size
        self.signal_names, self.h = controller.signal_names, controller.h
        self.kernel = RestartLaw(controller.kernel)
        self.reset()
