"""The compiled closed loop of chapter 8: the unicycle (96) under the sampled laws of chapter 5 on τ.

The fast path of case ``umr-et``'s runs. The reference is the generic engine
:func:`ccbook.sim.engine.simulate` driving :class:`~ccbook.sim.error_feedback.ErrorFeedback` around
:class:`~ccbook.methods.sampled.trigger.SwitchedSampler` (68)/(120) with :class:`Rule73` (73),
:class:`~ccbook.sim.controllers.EventTriggered` or :class:`~ccbook.sim.controllers.SampleAndHold`, and
:class:`~ccbook.sim.unicycle.Unicycle`; the kernel repeats their operations in the same order, so the
update instants agree exactly (``tests/test_kernels.py``). The plant, reference and error equations are
those of :mod:`ccbook.sim.unicycle_kernel`. Imports numba (only when a run needs it).

Notes
-----
Rule (73): update when W(u_held) > ρ W(σ(Ke)), W(u) = S_e eᵀRBσ(u), S_e = 1/(1 − eᵀRe), never before
h_min. The switched law (68)/(120): (73) outside ℰ(P), û = K2 e(t_k) every h̄ inside; a change of mode
sends at the first instant h_min allows. The channel carries τ; the robot applies (100) at every step
(or holds the wheel command itself with ``hold_wheels``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.limits import check_steps
from ccbook.sim.kernel_trajectory import kernel_trajectory
from ccbook.sim.unicycle_kernel import blown_up, curve_table, euler_step, pose_errors, reference_model, wheels
from ccbook.validation import as_matrix, as_positive, as_vector

__all__ = ["KINDS", "SIGNALS", "rule73", "sampler_step", "tracking_loop", "simulate_tracking"]

#: the kernel's code of each sampled law
KINDS = {"switched": 0, "event": 1, "periodic": 2, "every-h_min": 3}
#: the signals the loop records, in the order of its ``sig`` columns (``mode`` for the switched law only)
SIGNALS = ("e1", "e2", "e3", "tau1", "tau2", "mode")
_TOL = 1.0 - 1e-9


@numba.njit(cache=True)
def _dot_row(M, i, x):
    acc = 0.0
    for j in range(x.shape[0]):
        acc += M[i, j] * x[j]
    return acc


@numba.njit(cache=True)
def _clip(v, m):
    return min(max(v, -m), m)


@numba.njit(cache=True)
def _quad(M, x):
    acc = 0.0
    for i in range(x.shape[0]):
        acc += x[i] * _dot_row(M, i, x)
    return acc


@numba.njit(cache=True)
def rule73(e, R, BtR, K, lim, rho, held):
    """True when (73) asks for an update of ``held`` (2,) at the errors e (3,); R (3, 3), BᵀR, K (2, 3)."""
    gap = 1.0 - _quad(R, e)
    if gap == 0.0:
        gap = 1e-300
    w_held, w_now = 0.0, 0.0
    for i in range(held.shape[0]):
        s = _dot_row(BtR, i, e)
        w_held += s * _clip(held[i], lim[i])
        w_now += s * _clip(_dot_row(K, i, e), lim[i])
    return w_held / gap > rho * (w_now / gap)


@numba.njit(cache=True)
def _send(e, M, lim, saturate, held):
    for i in range(held.shape[0]):
        v = _dot_row(M, i, e)
        held[i] = _clip(v, lim[i]) if saturate else v


@numba.njit(cache=True)
def sampler_step(kind, t, e, K, K2, P, R, BtR, lim, rho, h_min, h_bar, state, held):
    """One call of the sampled law; returns whether it sent. ``held`` (2,) is the value on the channel.

    ``state`` (4,) = (last update, mode of the switched law, anything held (0/1), next sample of a
    periodic law), initially (−∞, −1, 0, 0). Kinds: :data:`KINDS`.
    """
    if kind >= 2:  # sample-and-hold: K2 every h̄, or σ(Ke) every h_min
        h = h_bar if kind == 2 else h_min
        if t >= state[3] - 1e-9 * h:
            _send(e, K2 if kind == 2 else K, lim, kind == 3, held)
            state[3] = (math.floor(t / h + 1e-9) + 1) * h
            return True
        return False
    since = t - state[0]
    if kind == 1:  # rule (73) with h_min
        ready = since >= h_min * _TOL
        if state[2] == 0.0 or (ready and rule73(e, R, BtR, K, lim, rho, held)):
            _send(e, K, lim, True, held)
            state[0], state[2] = t, 1.0
            return True
        return False
    if not since >= h_min * _TOL:
        return False
    inside = _quad(P, e) <= 1.0
    mode = 1.0 if inside else 0.0
    if mode != state[1] or state[2] == 0.0:
        send = True
    elif inside:
        send = since >= h_bar * _TOL
    else:
        send = rule73(e, R, BtR, K, lim, rho, held)
    if send:
        _send(e, K2 if inside else K, lim, not inside, held)
        state[0], state[1], state[2] = t, mode, 1.0
    return send


@numba.njit(cache=True)
def tracking_loop(
    kind, hold, x0, curve, W, K, K2, P, R, BtR, lim, rho, h_min, h_bar, limits, dt, X, U, S, sent
):
    """Euler steps of (96) under the sampled law on τ; returns (recorded states, diverged).

    Parameters
    ----------
    kind : int
        :data:`KINDS`.
    hold : bool
        Hold the wheel command between updates instead of τ.
    x0 : ndarray, shape (3,)
    curve : ndarray, shape (6, steps)
        :func:`ccbook.sim.unicycle_kernel.curve_table`.
    W : ndarray, shape (steps + 1, 2)
        The slips at t_k.
    K, K2 : ndarray, shape (2, 3)
        Lemma 7's and Lemma 9's gains.
    P, R : ndarray, shape (3, 3)
        ℰ(P) of the switch, ℰ(R) of (73); ``BtR`` = BᵀR, shape (2, 3).
    lim : ndarray, shape (2,)
        τ limits of σ.
    rho, h_min, h_bar, dt : float
    limits : ndarray, shape (2,)
        (v_max, ω_max) of the plant, (−1, −1) for none.
    X, U, S, sent : ndarray, shapes (steps + 1, 3), (steps + 1, 2), (steps + 1, 6), (steps,) bool
        Filled with the poses, wheel commands, :data:`SIGNALS` and the update flags.
    """
    steps = curve.shape[1]
    X[0] = x0
    e = np.empty(3)
    held = np.zeros(2)
    state = np.array([-np.inf, -1.0, 0.0, 0.0])
    v, om = 0.0, 0.0
    for k in range(steps):
        t = k * dt
        xd, yd, thd, vd, omd = reference_model(curve, k)
        e[0], e[1], e[2] = pose_errors(X[k, 0], X[k, 1], X[k, 2], xd, yd, thd)
        new = sampler_step(kind, t, e, K, K2, P, R, BtR, lim, rho, h_min, h_bar, state, held)
        sent[k] = new
        S[k, 0], S[k, 1], S[k, 2], S[k, 3], S[k, 4], S[k, 5] = e[0], e[1], e[2], held[0], held[1], state[1]
        if new or not hold:
            v, om = wheels(e[0], held[0], held[1], vd, omd)
        U[k, 0], U[k, 1] = v, om
        euler_step(X[k], v, om, W[k, 0], W[k, 1], limits[0], limits[1], dt, X[k + 1])
        if not k & 63 and blown_up(X[k + 1]):
            return k + 2, True
    return steps + 1, False


def simulate_tracking(kind: str, gains: dict, *, rho, h_min, h_bar, tau_max, reference, plant, x0,
                      t_final, dt, disturbance, hold_wheels=False):  # fmt: skip
    """The compiled closed loop: what the engine returns for the same law built from the same numbers.

    Parameters
    ----------
    kind : {"switched", "event", "periodic", "every-h_min"}
        (68)/(120), (73) with h_min, K2 every h̄, σ(K e) every h_min.
    gains : dict
        ``K``, ``K2`` (2, 3), ``P``, ``R`` (3, 3), ``B`` (3, 2) of the design.
    rho, h_min, h_bar : float
    tau_max : array_like, shape (2,)
        The τ limits of σ.
    reference : ccbook.sim.unicycle.Reference
    plant : ccbook.sim.unicycle.Unicycle
    x0 : array_like, shape (3,)
        Initial pose.
    t_final, dt : float
    disturbance : disturbance with ``samples(t) -> ndarray (N, 2)``
        Slips that depend on time only.
    hold_wheels : bool
        As :class:`ccbook.sim.error_feedback.ErrorFeedback`.

    Returns
    -------
    ccbook.sim.engine.Trajectory
        Signals ``e1, e2, e3, tau1, tau2`` (and ``mode`` for the switched law), ``updates``.

    Raises
    ------
    InvalidInput
        An unknown kind; too many steps (:func:`ccbook.limits.check_steps`), before any work.
    """
    if kind not in KINDS:
        raise InvalidInput("kind", kind, "must be one of " + ", ".join(KINDS))
    dt, t_final = as_positive("dt", dt), as_positive("t_final", t_final)
    h_min, h_bar = as_positive("h_min", h_min), as_positive("h_bar", h_bar)
    check_steps(t_final, dt)
    steps = int(round(t_final / dt))
    R = as_matrix("R", gains["R"], (3, 3))
    mats = [np.ascontiguousarray(as_matrix(k, gains[k], (2, 3))) for k in ("K", "K2")]
    BtR = np.ascontiguousarray(as_matrix("B", gains["B"], (3, 2)).T @ R)
    W = np.ascontiguousarray(disturbance.samples(np.arange(steps + 1) * dt), dtype=float).reshape(
        steps + 1, 2
    )
    X, U = np.empty((steps + 1, 3)), np.empty((steps + 1, 2))
    S, sent = np.empty((steps + 1, len(SIGNALS))), np.zeros(steps, dtype=np.bool_)
    count, diverged = tracking_loop(
        KINDS[kind], bool(hold_wheels), as_vector("x0", x0, 3), curve_table(reference, steps, dt), W,
        mats[0], mats[1], np.ascontiguousarray(as_matrix("P", gains["P"], (3, 3))), np.ascontiguousarray(R),
        BtR, as_vector("tau_max", tau_max, 2), float(rho), h_min, h_bar,
        np.array(plant.u_max or (-1.0, -1.0)), dt, X, U, S, sent,
    )  # fmt: skip
    names = SIGNALS if kind == "switched" else SIGNALS[:-1]
    return kernel_trajectory(dt, count, X, U, W, S, names, sent, diverged)
