"""The switched law (36) of chapter 4 as one kernel: the sampled predictor, the feedback, the held MPC input.

The law measures nothing. At every sample t_k = k h it takes ẑ_k (ẑ_0 = (x̲_0, x̄_0), then (35) from
ẑ_{k−1} under u_{k−1}: :func:`ccbook.methods.interval._kernels.sampled_step`), chooses u_k from ẑ_k alone
and holds it over the period:

- mode ``switched``: the MPC of Problem 1 while V(ẑ_k) = ẑ_kᵀRẑ_k > 1 (outside ℛ), the feedback (37)
  (:func:`~ccbook.methods.interval._kernels.feedback_input`, clipped to u_max) inside;
- mode ``mpc``: the MPC at every sample; mode ``feedback``: (37) at every sample.

The MPC is a cvxpy problem, so it is not in the kernel: its inputs are data, ``held[k]`` for sample k
(NaN where none was computed). They depend on nothing but ẑ_0 and the design (the predictor sequence
does not see the plant), so the controller object (:mod:`ccbook.methods.interval._controller`) computes
them in Python before a run, or as a run in plain Python reaches them; a run that meets an MPC sample
with no input sends NaN (and diverges) rather than something else. A run that started elsewhere than
the ``z0`` the inputs were computed from (a falsification run from the boundary of ℛ) has no MPC
inputs: it takes (37) where the MPC would be due (the MPC is not vectorised).

Two ways to carry the interval:

- :class:`IntervalLaw` (a simulation): the law integrates the continuous predictor (31) itself between
  samples, by explicit Euler with the steps of the run, restarted from ẑ_k at every sample, and
  reports it as the signals ``x_lo<i>``, ``x_hi<i>``;
- :class:`RestartLaw` (the falsification harness), the same law for a plant state that carries the
  interval, X = (x, z, ẑ_R) (n + 2n + 2n): the harness integrates z by (31) beside x, and the law's
  ``jump`` restarts z from ẑ_k at every sample (ẑ_0 is read from z at the first) and sets ẑ_R = ẑ_k
  from the sample at which ẑ_k first lies in ℛ (to ``IN_R``) on, zero before.

Signals: the interval (2n), ``mode`` (1 feedback, 0 MPC) and the commanded ``u_hat<j>`` (p) before the
clip (the MPC's own input at its samples). The state (:func:`state_size`): the next sampling instant,
the previous call's time, the sample count, the last sample's mode, level V(ẑ_k) and gap (how far the
continuous predictor restarted at t_{k−1} ended outside ẑ_k, ≤ 0 when the bound φ̄ holds), whether the
run follows ``z0``, whether ẑ has entered ℛ, a sent flag; ẑ_{k+1}, ẑ_k, the continuous interval, a
scratch row (2n each), the applied and the commanded input (p each).

Notes
-----
The functions called at every step take the law's fields into local names first (a NamedTuple's field
read outside a function's first block costs numba a reference count per array of the tuple, at every
call: the law holds eighteen), and the harness's step (:func:`restart_step`) holds no call to the
sample at all; a function that calls the sample still pays about 8 ns per array passed, at every call.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ccbook.methods.interval._kernels import (
    FeedbackGains,
    SampledModel,
    feedback_input,
    sampled_step,
    velocity,
)
from ccbook.sim._controllers import clip, next_instant, quadratic
from ccbook.sim._kernels import kernel

__all__ = [
    "IntervalLaw",
    "RestartLaw",
    "MODES",
    "IN_R",
    "state_size",
    "signal_names",
    "needs_input",
    "advance",
    "interval_step",
    "coming_sample",
    "sample_record",
]

#: the modes of (36), in the order of their code ``IntervalLaw.mode``
MODES = ("switched", "mpc", "feedback")
#: ẑ counts as inside ℛ for ẑ_R when V(ẑ) ≤ 1 + IN_R (the harness's level tolerance)
IN_R = 1e-9

_NEXT, _PREV, _K, _MODE, _LEVEL, _GAP, _FOLLOWS, _ENTERED, _SENT = range(9)
_HEAD = 9


@kernel
def _offsets(m, p):
    """Where ẑ_{k+1}, ẑ_k, the interval, the scratch row, u and û start in the state (2n = m)."""
    return _HEAD, _HEAD + m, _HEAD + 2 * m, _HEAD + 3 * m, _HEAD + 4 * m, _HEAD + 4 * m + p


def state_size(m: int, p: int) -> int:
    """Length of the law's state for a predictor of m = 2n states and p inputs."""
    return _HEAD + 4 * m + 2 * p


def signal_names(n: int, p: int) -> tuple[str, ...]:
    """``x_lo1 … x_hi<n>``, ``mode``, ``u_hat1 … u_hat<p>``."""
    interval = [f"x_lo{i + 1}" for i in range(n)] + [f"x_hi{i + 1}" for i in range(n)]
    return (*interval, "mode", *(f"u_hat{j + 1}" for j in range(p)))


@kernel
def interval_reset(law, state):
    """A new run from ẑ_0 = z0: nothing sent yet, the first call samples."""
    z0 = law.z0
    m = z0.shape[0]
    nxt, zk, zc, _, _, _ = _offsets(m, law.u_max.shape[0])
    for i in range(state.shape[0]):
        state[i] = 0.0
    state[_PREV] = -np.inf
    state[_FOLLOWS] = 1.0
    for i in range(m):
        state[nxt + i] = z0[i]
        state[zk + i] = z0[i]
        state[zc + i] = z0[i]


@kernel
def _due(state, t, h):
    """Whether t reaches the next sampling instant (within 1e-9 h)."""
    return t >= state[_NEXT] - 1e-9 * h


@kernel
def _wants_mpc(mode, value):
    """The rule of (36) at the level V(ẑ_k) = ``value``: MPC outside ℛ (switched), always (mpc), never."""
    return mode == 1 or (mode == 0 and not value <= 1.0)


@kernel
def _planned(state, held):
    """Whether the MPC input of the coming sample is in ``held``."""
    k = int(state[_K])
    return k < held.shape[0] and held[k, 0] == held[k, 0]


@kernel
def needs_input(law, state, t):
    """Whether the call at t samples and needs an MPC input that ``held`` does not have yet."""
    R, held, mode, h = law.R, law.held, law.mode, law.h
    if not _due(state, t, h) or state[_FOLLOWS] != 1.0:
        return False
    return _wants_mpc(mode, quadratic(R, state[_HEAD : _HEAD + R.shape[0]])) and not _planned(state, held)


@kernel
def _gap(state, z, zc):
    """max(x̲_k − x̲(t_k⁻), x̄(t_k⁻) − x̄_k): the continuous predictor's excess over ẑ_k (0 at the first)."""
    if state[_K] == 0.0:
        return 0.0
    n = z.shape[0] // 2
    top = -np.inf
    for i in range(n):
        top = max(top, z[i] - zc[i], zc[n + i] - z[n + i])
    return top


@kernel
def _sample(sampled, gains, R, u_max, held, h, mode, state, t):  # noqa: PLR0917 (numba kernel)
    """Sample k: u_k and û_k from ẑ_k, then ẑ_{k+1} by (35); the interval restarts from ẑ_k."""
    m, p = R.shape[0], u_max.shape[0]
    nxt, zk, zc, _, ua, uh = _offsets(m, p)
    z = state[nxt : nxt + m]
    gap = _gap(state, z, state[zc : zc + m])
    value = quadratic(R, z)
    wanted = _wants_mpc(mode, value)
    mpc = wanted and state[_FOLLOWS] == 1.0
    k = int(state[_K])
    if mpc:
        missing = not _planned(state, held)  # no input computed for this MPC sample: none is sent
        for j in range(p):
            state[uh + j] = np.nan if missing else held[k, j]
            state[ua + j] = state[uh + j]
    else:
        feedback_input(gains, sampled, z, state[uh : uh + p])
        for j in range(p):
            state[ua + j] = clip(state[uh + j], u_max[j])
    for i in range(m):
        state[zk + i] = z[i]
        state[zc + i] = z[i]
    sampled_step(sampled, state[zk : zk + m], state[ua : ua + p], z)
    state[_MODE] = 0.0 if mpc else 1.0
    state[_LEVEL], state[_GAP] = value, gap
    state[_NEXT] = next_instant(t, h)
    state[_K] = k + 1


@kernel
def _integrate(ip, state, t, m, p):
    """The interval's Euler step of (31) from the previous call's time to t under the held u."""
    _, _, zc, dz, ua, _ = _offsets(m, p)
    if state[_PREV] > -np.inf:
        dt = t - state[_PREV]
        velocity(ip, state[zc : zc + m], state[ua : ua + p], state[dz : dz + m])
        for i in range(m):
            state[zc + i] = state[zc + i] + dt * state[dz + i]
    state[_PREV] = t


@kernel
def _output(state, m, p, u, sig):
    """The held u, and the signals: the interval, the mode, the commanded û."""
    _, _, zc, _, ua, uh = _offsets(m, p)
    for j in range(p):
        u[j] = state[ua + j]
        sig[m + 1 + j] = state[uh + j]
    for i in range(m):
        sig[i] = state[zc + i]
    sig[m] = state[_MODE]


@kernel
def interval_step(law, state, t, x, u, sig):
    """The interval's Euler step, the sample when t reaches it, and the held u_k (x is not read)."""
    sampled, gains, R, u_max, held = law.sampled, law.gains, law.R, law.u_max, law.held
    h, mode, ip = law.h, law.mode, sampled.ip
    m, p = R.shape[0], u_max.shape[0]
    _integrate(ip, state, t, m, p)
    sent = _due(state, t, h)
    if sent:
        _sample(sampled, gains, R, u_max, held, h, mode, state, t)
    _output(state, m, p, u, sig)
    return sent


@kernel
def advance(law, state, j, stop, dt):
    """Step the law alone (it measures nothing) at t = i dt from i = j until a sample is due or i = ``stop``.

    Returns the index i it stopped at (the controller object runs the samples, with their MPC input).
    """
    h, p, m = law.h, law.u_max.shape[0], law.R.shape[0]
    x, u, sig = np.zeros(0), np.empty(p), np.empty(m + 1 + p)
    while j < stop and not _due(state, j * dt, h):
        interval_step(law, state, j * dt, x, u, sig)
        j += 1
    return j


class IntervalLaw(NamedTuple):
    """The numbers of the switched law (36) (module notes).

    ``sampled`` (35) (with (31) inside), ``gains`` of (37), ℛ's ``R`` (2n, 2n), ``u_max`` (p,), the period
    ``h``, ``z0`` (2n,), ``mode`` (index in :data:`MODES`), ``held`` (K, p) the MPC's input of sample k
    (NaN where none).
    """

    sampled: SampledModel
    gains: FeedbackGains
    R: np.ndarray
    u_max: np.ndarray
    h: float
    z0: np.ndarray
    mode: int
    held: np.ndarray
    reset = interval_reset
    step = interval_step


@kernel
def restart_reset(law, state):
    """A new run (ẑ_0 is read from the plant state at the first sample)."""
    interval_reset(law.law, state)


@kernel
def restart_jump(law, state, t, x):
    """At a sample: ẑ_k (from z at the first), u_k, and z, ẑ_R of the plant state restarted (module notes)."""
    inner = law.law
    sampled, gains, R, u_max, held, z0 = (
        inner.sampled,
        inner.gains,
        inner.R,
        inner.u_max,
        inner.held,
        inner.z0,
    )
    h, mode = inner.h, inner.mode
    if not _due(state, t, h):
        return False
    m = z0.shape[0]
    n = m // 2
    if state[_K] == 0.0:
        same = True
        for i in range(m):
            state[_HEAD + i] = x[n + i]
            same = same and x[n + i] == z0[i]
        state[_FOLLOWS] = 1.0 if same else 0.0
    _sample(sampled, gains, R, u_max, held, h, mode, state, t)
    state[_SENT] = 1.0
    if state[_LEVEL] <= 1.0 + IN_R:
        state[_ENTERED] = 1.0
    inside = state[_ENTERED] == 1.0
    zk = _offsets(m, u_max.shape[0])[1]
    for i in range(m):
        x[n + i] = state[zk + i]
        x[n + m + i] = state[zk + i] if inside else 0.0
    return True


@kernel
def restart_step(law, state, t, x, u, sig):
    """The held u_k and the signals; sent at the step whose ``jump`` sampled."""
    sent = state[_SENT] == 1.0
    state[_SENT] = 0.0
    _output(state, law.law.R.shape[0], law.law.u_max.shape[0], u, sig)
    return sent


class RestartLaw(NamedTuple):
    """:class:`IntervalLaw` ``law`` for the plant state X = (x, z, ẑ_R) of the harness (module notes)."""

    law: IntervalLaw
    reset = restart_reset
    step = restart_step
    jump = restart_jump


def coming_sample(state, m: int) -> tuple[int, np.ndarray]:
    """(k, ẑ_k) of the sample the law takes next (from its state, in Python; m = 2n)."""
    return int(state[_K]), state[_HEAD : _HEAD + m].copy()


def sample_record(state, m: int, p: int) -> dict:
    """The last sample as the controller's log has it (from a law's state, in Python)."""
    _, zk, _, _, ua, _ = _offsets(m, p)
    return {
        "k": int(state[_K]) - 1,
        "z": state[zk : zk + m].copy(),
        "u": state[ua : ua + p].copy(),
        "mode": float(state[_MODE]),
        "level": float(state[_LEVEL]),
        "sample_gap": float(state[_GAP]),
    }
