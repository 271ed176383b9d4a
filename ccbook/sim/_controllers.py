"""Control laws and the controller protocol of the simulation engine.

The protocol
------------
A controller is any object with

- ``reset()`` — forget held values and update times before a new run;
- ``__call__(t, x) -> u`` — ``x`` and ``u`` are tuples of Python floats (the engine works on plain
  floats for speed: a numpy call on a scalar costs more than the whole Euler step);
- optionally ``updated`` — set by ``__call__`` to whether a new value was sent at this call
  (sampled and event-triggered laws); the engine records those instants;
- optionally ``signals`` — a dict of named floats set by ``__call__`` (for example ``s``, ``u_0``,
  ``u_I``) that the engine records beside u.

The saturation σ of (9) and the dead-zone φ(u) = σ(u) − u are also given in vectorized numpy form
for analysis and plots.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_bound, as_matrix, as_positive
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import (
    KernelLaw,
    KernelTrigger,
    compiled,
    fires,
    kernel,
    part,
    reset,
    step,
    trigger_part,
    twin,
)

__all__ = [
    "saturation",
    "dead_zone",
    "Linear",
    "SaturatedLinear",
    "SampleAndHold",
    "EventTriggered",
    "LinearLaw",
    "HoldLaw",
    "EventLaw",
    "clip",
    "send_or_hold",
    "quadratic",
    "row_dot",
    "next_instant",
]


def saturation(u, u_max):
    """σ(u) of (9), elementwise: u clipped to [−u_max, u_max]; u shape (..., p), u_max (p,) or scalar.

    Parameters
    ----------
    u : array_like, shape (..., p)
        The input before the actuator.
    u_max : float or array_like, shape (p,)
        The actuator bounds, positive and finite (one per channel, or one for all).

    Returns
    -------
    ndarray, shape (..., p)
        σ(u), as floats.

    Raises
    ------
    InvalidInput
        If some ``u_max`` is not positive and finite.
    """
    u_max = np.asarray(u_max, dtype=float)
    if np.any(u_max <= 0) or np.any(~np.isfinite(u_max)):
        raise InvalidInput("u_max", u_max, "must be positive and finite")
    return np.clip(np.asarray(u, dtype=float), -u_max, u_max)


def dead_zone(u, u_max):
    """φ(u) = σ(u) − u (section 2.3): zero inside the linear region, opposes u outside it.

    Parameters
    ----------
    u : array_like, shape (..., p)
        The input before the actuator.
    u_max : float or array_like, shape (p,)
        The actuator bounds of :func:`saturation`.

    Returns
    -------
    ndarray, shape (..., p)
        φ(u) = σ(u) − u.
    """
    return saturation(u, u_max) - np.asarray(u, dtype=float)


def _limits(u_max, p: int) -> tuple[float, ...]:
    return tuple(float(v) for v in as_bound("u_max", u_max, p))


@kernel
def clip(v, m):
    """σ of (9) on one channel: v clipped to [−m, m] (m = ∞: unclipped)."""
    return min(max(v, -m), m)


@kernel
def row_dot(M, i, x):
    """(M x)_i for M (m, n) and x (n,) (x may be longer: its first n entries)."""
    acc = 0.0
    for j in range(M.shape[1]):
        acc += M[i, j] * x[j]
    return acc


@kernel
def quadratic(R, x):
    """xᵀ R x for x (n,), R (n, n) (R may cover only the first rows of a longer x)."""
    acc = 0.0
    for i in range(R.shape[0]):
        acc += x[i] * row_dot(R, i, x)
    return acc


@kernel
def linear_reset(law, state):
    """Nothing is held."""


@kernel
def linear_step(law, state, t, x, u, sig):
    """U = σ(K x) (row by row, σ at ``law.u_max``; ∞ for the unsaturated u = K x); always sends."""
    K, lim = law.K, law.u_max
    for i in range(K.shape[0]):
        acc = 0.0
        for j in range(K.shape[1]):
            acc += K[i, j] * x[j]
        u[i] = clip(acc, lim[i])
    return True


class LinearLaw(NamedTuple):
    """The numbers of :class:`Linear` and :class:`SaturatedLinear`: K (p, n) and u_max (p,)."""

    K: np.ndarray
    u_max: np.ndarray
    reset = linear_reset
    step = linear_step


class Linear(KernelLaw):
    """u = K x, with K of shape (p, n).

    Parameters
    ----------
    K : array_like, shape (p, n)
        The state-feedback gain (unsaturated: the plant receives K x as it is).
    """

    def __init__(self, K):
        self.K = as_matrix("K", K)
        self.p = self.K.shape[0]
        self.kernel = LinearLaw(np.ascontiguousarray(self.K), np.full(self.p, np.inf))
        self.reset()


class SaturatedLinear(Linear):
    """u = σ(K x): the saturated linear feedback of section 2.3.

    Parameters
    ----------
    K : array_like, shape (p, n)
    u_max : float or array_like, shape (p,)
    """

    def __init__(self, K, u_max):
        super().__init__(K)
        self.u_max = _limits(u_max, self.K.shape[0])
        self.kernel = self.kernel._replace(u_max=np.array(self.u_max))
        self.reset()


def _inputs(inner, p: int | None) -> int:
    """The input size of a law around ``inner``: its own ``p``, or ``p`` given for a plain controller."""
    size = getattr(inner, "p", p)
    if size is None:
        raise InvalidInput("p", p, "the input size is needed for a controller without attribute p")
    return int(size)


@kernel
def next_instant(t: float, h: float) -> float:
    """The first sampling instant k·h after t (a sample within 1e-9·h of t counts as t itself).

    Computed in one step, so a period far below the simulation step costs nothing.

    Examples
    --------
    >>> next_instant(0.0, 0.2), next_instant(0.2 - 1e-12, 0.2)
    (0.2, 0.4)
    """
    return (math.floor(t / h + 1e-9) + 1) * h


@kernel
def hold_reset(law, state):
    """Nothing held: the first call samples (state = next instant, held u (p), the inner law's state)."""
    state[0] = 0.0
    reset(law.inner, state[1 + law.p :])


@twin
def send_or_hold(sent, inner, inner_state, signals, held, t, x, u):  # noqa: PLR0917 (numba kernel)
    """Sent: u = inner(t, x), kept in ``held``; else u = ``held``. Returns ``sent``.

    ``inner_state`` is the inner law's state, ``signals`` the number of signals it writes. The one
    step of every law that holds a value between updates (sample-and-hold, event-triggered, (68)).
    """
    if sent:
        step(inner, inner_state, t, x, u, np.empty(signals))
        for i in range(held.shape[0]):
            held[i] = u[i]
    else:
        for i in range(held.shape[0]):
            u[i] = held[i]
    return sent


@kernel
def hold_step(law, state, t, x, u, sig):
    """u(t) = inner(t_k, x(t_k)) on [t_k, t_k + h): sample when t reaches the next instant."""
    p = law.p
    sent = t >= state[0] - 1e-9 * law.h
    if sent:
        state[0] = next_instant(t, law.h)
    return send_or_hold(sent, law.inner, state[1 + p :], law.inner_signals, state[1 : 1 + p], t, x, u)


class HoldLaw(NamedTuple):
    """The numbers of :class:`SampleAndHold`: the inner law's, the period h, p and the inner signal count."""

    inner: tuple
    h: float
    p: int
    inner_signals: int
    reset = hold_reset
    step = hold_step


class SampleAndHold(KernelLaw):
    """Zero-order hold of another law with period h: u(t) = inner(t_k, x(t_k)) on [t_k, t_k + h).

    Sampling instants are t_k = k h, detected with a relative tolerance of 1e-9 so that a step
    size dividing h samples exactly every h/dt steps.

    Parameters
    ----------
    inner : law
        The law held between samples (any ccbook law: ``inner(t, x)`` gives u, shape (p,)).
    h : float
        The sampling period [s], positive.
    p : int, optional
        The number of inputs, if ``inner`` does not say (its ``p`` attribute).
    """

    def __init__(self, inner, h: float, p: int | None = None):
        self.inner = inner
        self.h = as_positive("h", h)
        self.p = _inputs(inner, p)
        self.compiled = compiled(inner)
        self.state_size = 1 + self.p + getattr(inner, "state_size", 0)
        self.kernel = HoldLaw(part(inner), self.h, self.p, len(getattr(inner, "signal_names", ())))
        self.reset()


@kernel
def event_reset(law, state):
    """Nothing held (state = last update time, −∞ before the first; held u (p); the inner law's state)."""
    state[0] = -np.inf
    reset(law.inner, state[1 + law.p :])


@kernel
def event_step(law, state, t, x, u, sig):
    """Send inner(t, x) at the first call and when the trigger fires, h_min after the last update."""
    p = law.p
    sent = state[0] == -np.inf or (
        t - state[0] >= law.h_min * (1.0 - 1e-9) and fires(law.trigger, t, x, state[1 : 1 + p])
    )
    if sent:
        state[0] = t
    return send_or_hold(sent, law.inner, state[1 + p :], law.inner_signals, state[1 : 1 + p], t, x, u)


class EventLaw(NamedTuple):
    """The numbers of :class:`EventTriggered`: the inner law's, the trigger's, h_min, p, inner signals."""

    inner: tuple
    trigger: tuple
    h_min: float
    p: int
    inner_signals: int
    reset = event_reset
    step = event_step


class EventTriggered(KernelLaw):
    """Send a new value only when ``trigger(t, x, u_held)`` says so, never faster than h_min.

    Parameters
    ----------
    inner : controller
        The law evaluated at each update.
    trigger : callable
        ``trigger(t, x, u_held) -> bool``; True requests an update (an event hook, such as the
        rule (73) of chapter 5, :class:`ccbook.methods.sampled._trigger.Rule73`, a
        :class:`~ccbook.sim._kernels.KernelTrigger`; any other callable runs in plain Python).
    h_min : float
        Minimum inter-update time, always enforced (Algorithm 5.1).
    p : int, optional
        The input size, for an ``inner`` without attribute ``p``.

    Notes
    -----
    The first call sends; afterwards the trigger is asked only once h_min has passed since the last
    update (with a relative tolerance of 1e-9), and inner(t, x) is sent when it fires.
    """

    def __init__(self, inner, trigger: Callable[..., bool], h_min: float, p: int | None = None):
        self.inner, self.trigger = inner, trigger
        self.h_min = as_positive("h_min", h_min)
        self.p = _inputs(inner, p)
        self.compiled = compiled(inner) and isinstance(trigger, KernelTrigger)
        self.state_size = 1 + self.p + getattr(inner, "state_size", 0)
        inner_signals = len(getattr(inner, "signal_names", ()))
        self.kernel = EventLaw(part(inner), trigger_part(trigger), self.h_min, self.p, inner_signals)
        self.reset()
