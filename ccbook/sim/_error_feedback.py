"""A law in tracking-error coordinates driving the unicycle: pose → e (97) → τ → wheel command u.

Chapter 8 designs its laws for the error dynamics (119), whose input is the virtual τ of (100). The
robot receives the wheel command u = (v, ω) = (v_d cos e1 − τ2, ω_d − τ1)
(:func:`ccbook.sim._unicycle.wheels`). What the communication channel carries is τ (held between
updates, as Lemmas 8 and 9 assume); the feed-forward v_d, ω_d and cos e1 are evaluated on board at
every step (the QBot2 runs its odometry on board).

:class:`ErrorFeedback` is a law made of a law (:mod:`ccbook.sim._kernels`): its kernel
(:func:`feedback_step`) computes the reference (98) at t and the errors (97) with the kernels of
:mod:`ccbook.sim._unicycle`, calls the inner law's kernel on e and turns its τ into the wheel command.
"""

from __future__ import annotations

from typing import NamedTuple

from ccbook.sim._kernels import KernelLaw, compiled, kernel, part, reset, step
from ccbook.sim._unicycle import CurveModel, pose_errors, reference_model, wheels

__all__ = ["ErrorFeedback", "FeedbackLaw", "feedback_step", "FEEDBACK_SIGNALS"]

#: the signals this law adds to the inner law's (after them)
FEEDBACK_SIGNALS = ("e1", "e2", "e3", "tau1", "tau2")
#: the law's own part of the state: wheels held (0/1), the held (v, ω), e (3), τ (2)
_OWN = 8


@kernel
def feedback_reset(law, state):
    """Nothing held; the inner law's state restarts (state[8:])."""
    for i in range(_OWN):
        state[i] = 0.0
    reset(law.inner, state[_OWN:])


@kernel
def feedback_step(law, state, t, x, u, sig):
    """The wheel command for the inner law's τ at the errors of the pose x = (x, y, θ) from the reference.

    The inner law sees e = state[3:6] and writes τ into state[6:8] and its signals into the first
    entries of ``sig``; with ``hold_wheels`` the wheel command itself is held between its updates.
    """
    xd, yd, thd, vd, omd = reference_model(law.ref, t)
    e1, e2, e3 = pose_errors(x[0], x[1], x[2], xd, yd, thd)
    state[3], state[4], state[5] = e1, e2, e3
    m = law.inner_signals
    sent = step(law.inner, state[_OWN:], t, state[3:6], state[6:8], sig[:m])
    tau1, tau2 = state[6], state[7]
    sig[m], sig[m + 1], sig[m + 2], sig[m + 3], sig[m + 4] = e1, e2, e3, tau1, tau2
    if law.hold_wheels and state[0] == 1.0 and not sent:
        u[0], u[1] = state[1], state[2]
    else:
        u[0], u[1] = wheels(e1, tau1, tau2, vd, omd)
        state[0], state[1], state[2] = 1.0, u[0], u[1]
    return sent


class FeedbackLaw(NamedTuple):
    """The numbers of :class:`ErrorFeedback`: the inner law's, the reference's, hold_wheels, inner signals."""

    inner: tuple
    ref: CurveModel
    hold_wheels: bool
    inner_signals: int
    reset = feedback_reset
    step = feedback_step


class ErrorFeedback(KernelLaw):
    """Wrap a controller of e = (e1, e2, e3) into a controller of the pose (x, y, θ).

    Parameters
    ----------
    inner : controller
        ``inner(t, e) -> τ`` (a law of :mod:`ccbook.sim._controllers` or :mod:`ccbook.methods.sampled`,
        or a controller of one's own, then run in plain Python); its update instants and the signals
        of its kernel (``signal_names``) are passed through, with ``e1``, ``e2``, ``e3``, ``tau1``,
        ``tau2`` added to the signals.
    reference : ccbook.sim._unicycle.Reference
        ``reference(t) -> (x_d, y_d, θ_d, v_d, ω_d)``.
    hold_wheels : bool
        Hold the wheel command (v, ω) itself between updates, as (96) of chapter 8 writes
        u(t) = u(t_k), instead of τ: then τ drifts by ω_d(t) − ω_d(t_k) and v_d cos e1 between updates,
        which Lemmas 8 and 9 do not cover.
    """

    p = 2

    def __init__(self, inner, reference, hold_wheels: bool = False):
        self.inner, self.reference, self.hold_wheels = inner, reference, bool(hold_wheels)
        names = tuple(getattr(inner, "signal_names", ()))
        self.signal_names = names + FEEDBACK_SIGNALS
        self.state_size = _OWN + getattr(inner, "state_size", 0)
        self.compiled = compiled(inner)
        self.kernel = FeedbackLaw(part(inner), reference.kernel, self.hold_wheels, len(names))
        self.reset()
