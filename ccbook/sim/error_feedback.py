"""A law in tracking-error coordinates driving the unicycle: pose → e (97) → τ → wheel command u.

Chapter 8 designs its laws for the error dynamics (119), whose input is the virtual τ of (100). The
robot receives the wheel command u = (v, ω) = (v_d cos e1 − τ2, ω_d − τ1)
(:func:`ccbook.sim.unicycle.inputs_from_virtual`). What the communication channel carries is τ
(held between updates, as Lemmas 8 and 9 assume); the feed-forward v_d, ω_d and cos e1 are
evaluated on board at every step (the QBot2 runs its odometry on board).

This is the reference implementation, run by the generic engine; case ``umr-et`` runs its own laws
through the compiled loop :mod:`ccbook.methods.sampled.tracking_loop`, which repeats these operations.
"""

from __future__ import annotations

import math

from ccbook.sim.unicycle import wrap_angle

__all__ = ["ErrorFeedback"]


class ErrorFeedback:
    """Wrap a controller of e = (e1, e2, e3) into a controller of the pose (x, y, θ).

    Parameters
    ----------
    inner : controller
        ``inner(t, e) -> τ`` (the engine's protocol, on the errors); its ``updated`` and ``signals``
        are passed through, with ``e1``, ``e2``, ``e3``, ``tau1``, ``tau2`` added to the signals.
    reference : ccbook.sim.unicycle.Reference
        ``reference(t) -> (x_d, y_d, θ_d, v_d, ω_d)``.
    hold_wheels : bool
        Hold the wheel command (v, ω) itself between updates, as (96) of chapter 8 writes
        u(t) = u(t_k), instead of τ: then τ drifts by ω_d(t) − ω_d(t_k) and v_d cos e1 between updates,
        which Lemmas 8 and 9 do not cover.
    """

    def __init__(self, inner, reference, hold_wheels: bool = False):
        self.inner = inner
        self.reference = reference
        self.hold_wheels = bool(hold_wheels)
        self.reset()

    def reset(self) -> None:
        """Reset the inner law."""
        self.inner.reset()
        self.updated = False
        self.signals: dict[str, float] = {}
        self._wheels: tuple = ()

    def __call__(self, t: float, x: tuple) -> tuple:
        """The wheel command (v, ω) at pose x = (x, y, θ)."""
        xd, yd, thd, vd, omd = self.reference(t)
        c, s = math.cos(x[2]), math.sin(x[2])
        dx, dy = xd - x[0], yd - x[1]
        e1 = wrap_angle(thd - x[2])
        e = (e1, c * dx + s * dy, c * dy - s * dx)
        tau = self.inner(t, e)
        self.updated = getattr(self.inner, "updated", True)
        sig = dict(getattr(self.inner, "signals", {}))
        sig.update(e1=e[0], e2=e[1], e3=e[2], tau1=tau[0], tau2=tau[1])
        self.signals = sig
        if self.hold_wheels and self._wheels and not self.updated:
            return self._wheels
        self._wheels = (vd * math.cos(e1) - tau[1], omd - tau[0])
        return self._wheels
