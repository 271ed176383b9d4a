"""The closed-loop engine: fixed-step explicit Euler (the thesis's method) or RK4.

The engine knows only the protocols of :mod:`ccbook.sim.plants` (plant), :mod:`ccbook.sim._controllers`
(controller) and :mod:`ccbook.sim._disturbances` (w). It steps in plain Python floats, which for the
small plants of the thesis is several times faster than numpy on scalars, and returns a
time-major :class:`Trajectory` of numpy arrays.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from itertools import chain
from types import MappingProxyType

import numpy as np

from ccbook._validation import as_positive, as_vector
from ccbook.core._affine import columns, compile_affine
from ccbook.errors import InvalidInput
from ccbook.limits import check_steps
from ccbook.sim._disturbances import Zero

__all__ = ["Trajectory", "simulate", "metrics", "check_loop"]

_BLOW_UP = 1e8


@dataclass(frozen=True)
class Trajectory:
    """A simulated run, time-major.

    Attributes
    ----------
    t : ndarray, shape (N,)
    x : ndarray, shape (N, n)
        x[k] is the state at t[k].
    u : ndarray, shape (N, p)
        u[k] is the controller output held on [t[k], t[k+1]); the last row repeats the one before.
    w : ndarray, shape (N, q)
        The disturbance at t[k].
    updates : ndarray, shape (m,)
        Instants at which the controller sent a new value.
    signals : mapping of str → ndarray (N,)
        Named extra signals the controller exposed (s, u_0, u_I, mode, ...).
    diverged : bool
        The run stopped early because the state left |x| ≤ 1e8 or became NaN.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    w: np.ndarray
    updates: np.ndarray
    signals: Mapping[str, np.ndarray] = field(default_factory=dict)
    diverged: bool = False

    def __post_init__(self):
        object.__setattr__(self, "signals", MappingProxyType(dict(self.signals)))

    @property
    def dt(self) -> float:
        """The fixed step."""
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0


def check_loop(plant, controller, disturbance=None) -> None:
    """``InvalidInput`` unless plant, controller and disturbance are the objects a loop calls.

    The plant is callable (with an integer ``n``, if it has one: a plain function may be a plant), the
    controller is callable with ``reset()`` (the controllers of :mod:`ccbook.sim._controllers`), the
    disturbance is callable or None.
    """
    if not callable(plant) or not isinstance(getattr(plant, "n", 0), int | np.integer):
        raise InvalidInput("plant", plant, "must be a plant: plant(t, x, u, w) -> dx (an integer n, if any)")
    if not callable(controller) or not callable(getattr(controller, "reset", None)):
        raise InvalidInput(
            "controller",
            controller,
            "must be a control law of ccbook.sim._controllers (callable, with reset())",
        )
    if disturbance is not None and not callable(disturbance):
        raise InvalidInput("disturbance", disturbance, "must be a disturbance w(t, x) -> tuple, or None")


def simulate(
    plant,
    controller,
    x0,
    *,
    t_final: float,
    dt: float = 1e-3,
    disturbance=None,
    method: str = "euler",
) -> Trajectory:
    """Simulate ẋ = f(t, x, u, w) in closed loop with a fixed step.

    Parameters
    ----------
    plant : callable
        ``plant(t, x, u, w) -> dx`` on tuples of floats, with attribute ``n``.
    controller : controller
        See :mod:`ccbook.sim._controllers`; it is ``reset()`` first. It is called once per step and its
        output is held over the step (also inside the RK4 stages).
    x0 : array_like, shape (n,)
    t_final : float
        End time; the run has ``round(t_final / dt) + 1`` samples.
    dt : float
        Step (the thesis uses 1e-3 with explicit Euler).
    disturbance : callable, optional
        ``w(t, x) -> tuple``; default zero with q = plant.q (or 0).
    method : {"euler", "rk4"}

    Returns
    -------
    Trajectory

    Raises
    ------
    InvalidInput
        Before any step: a bad x0, dt or t_final; more than ``ccbook.limits.MAX_STEPS`` steps, or
        more than ``MAX_SAMPLES`` samples of a controller with a period ``h``; a controller or
        disturbance whose output has the wrong size for the plant.

    Examples
    --------
    >>> import numpy as np
    >>> from ccbook import Linear, LinearPlant, simulate
    >>> plant = LinearPlant(np.array([[0.0, 1.0], [-1.0, -1.0]]), np.array([[0.0], [1.0]]))
    >>> traj = simulate(plant, Linear([[0.0, 0.0]]), [1.0, 0.0], t_final=10.0, dt=1e-2)
    >>> traj.x.shape, bool(np.linalg.norm(traj.x[-1]) < 0.05)
    ((1001, 2), True)
    """
    x = tuple(float(v) for v in as_vector("x0", x0, getattr(plant, "n", None)))
    dt = as_positive("dt", dt)
    t_final = as_positive("t_final", t_final)
    if method not in ("euler", "rk4"):
        raise InvalidInput("method", method, "must be 'euler' or 'rk4'")
    check_steps(t_final, dt)
    steps = int(round(t_final / dt))
    period = getattr(controller, "h", None)
    if isinstance(period, float | int) and period > 0:
        check_steps(t_final, float(period), "h")
    wfun = disturbance if disturbance is not None else Zero(getattr(plant, "q", 0))
    controller.reset()
    _check_sizes(plant, controller, wfun, x)
    track_updates = hasattr(controller, "updated")
    has_signals = hasattr(controller, "signals")
    euler = method == "euler"
    n = len(x)
    step = compile_affine(np.hstack([np.eye(n), dt * np.eye(n)]), columns(("x", n), ("d", n)), "x, d")
    rk4 = None if euler else _rk4_step(plant, wfun, dt)
    xs, us, ws, sig, ups = [x], [], [], [], []
    diverged = False
    for k in range(steps):
        t = k * dt
        u = controller(t, x)
        w = wfun(t, x)
        if track_updates and controller.updated:
            ups.append(t)
        if has_signals:
            sig.append(controller.signals)
        if euler:
            x = step(x, plant(t, x, u, w))  # x + dt·f(t, x, u, w), compiled for this n and dt
        else:
            x = rk4(t, x, u, w)
        us.append(u)
        ws.append(w)
        xs.append(x)
        if not k & 63 and not all(abs(v) < _BLOW_UP for v in x):
            diverged = True
            break
    n_rec = len(xs)
    t_arr = dt * np.arange(n_rec)
    if us:
        us.append(us[-1])
        ws.append(ws[-1])
        if sig:
            sig.append(sig[-1])
    u_arr = _stack(us, n_rec)
    w_arr = _stack(ws, n_rec)
    signals = {name: np.array([s[name] for s in sig]) for name in (sig[0] if sig else {})}
    updates = np.array(ups) if track_updates else t_arr[:-1].copy()
    return Trajectory(t_arr, _stack(xs, n_rec), u_arr, w_arr, updates, signals, diverged)


def _check_sizes(plant, controller, wfun, x) -> None:
    """One trial evaluation at t = 0: the outputs fit the plant (the controller is reset after it)."""
    u = _trial("controller", lambda: controller(0.0, x), getattr(plant, "p", None), len(x))
    w = _trial("disturbance", lambda: wfun(0.0, x), getattr(plant, "q", None), len(x))
    _trial("controller and disturbance", lambda: plant(0.0, x, u, w), len(x), len(x))
    controller.reset()


def _trial(name: str, call, size: int | None, n: int) -> tuple:
    """``call()`` as a tuple of ``size`` values; ``InvalidInput`` naming ``name`` if it fails."""
    try:
        out = tuple(call())
    except InvalidInput:
        raise
    except (TypeError, ValueError, IndexError, ArithmeticError) as exc:
        raise InvalidInput(name, f"{type(exc).__name__}: {exc}", f"must fit the plant (n = {n})") from None
    if size is not None and len(out) != size:
        raise InvalidInput(
            name, out, f"must return {size} value(s) for this plant (n = {n}), returned {len(out)}"
        )
    return out


def _stack(rows: list[tuple], count: int) -> np.ndarray:
    """Rows of equal-length float tuples as a (count, width) array (fromiter: 3x faster than array)."""
    width = len(rows[0]) if rows else 0
    flat = np.fromiter(chain.from_iterable(rows), dtype=float, count=count * width)
    return flat.reshape(count, width)


def _rk4_step(plant, wfun, dt):
    """The RK4 step ``step(t, x, u, w)`` of ``plant`` over ``dt`` (u held, w re-evaluated at the stages)."""
    half, sixth = 0.5 * dt, dt / 6.0

    def step(t, x, u, w):
        k1 = plant(t, x, u, w)
        x2 = tuple([a + half * b for a, b in zip(x, k1)])
        w2 = wfun(t + half, x2)
        k2 = plant(t + half, x2, u, w2)
        k3 = plant(t + half, tuple([a + half * b for a, b in zip(x, k2)]), u, w2)
        x4 = tuple([a + dt * b for a, b in zip(x, k3)])
        k4 = plant(t + dt, x4, u, wfun(t + dt, x4))
        return tuple([a + sixth * (b + 2.0 * c + 2.0 * e + f) for a, b, c, e, f in zip(x, k1, k2, k3, k4)])

    return step


def metrics(traj: Trajectory, polytope=None, u_max=None, *, error=None) -> dict:
    """The command line's simulation metrics (README, "The command line").

    Parameters
    ----------
    traj : Trajectory
    polytope : ccbook.core.sets.Polytope, optional
        State constraints: ``max_constraint`` is max over time and faces of b_i x(t).
    u_max : array_like (p,), optional
    error : ndarray, shape (N, r), optional
        Error signals for ``rms`` and ``final_error_norm`` (default: the state itself).

    Returns
    -------
    dict
        ``max_constraint``, ``max_abs_u``, ``u_max``, ``final_error_norm``, ``rms``, ``updates``,
        ``min_inter_update``, ``diverged``.
    """
    err = traj.x if error is None else np.asarray(error, dtype=float).reshape(traj.t.size, -1)
    gaps = np.diff(traj.updates)
    out = {
        "max_constraint": None if polytope is None else float(np.max(polytope.max_constraint(traj.x))),
        "max_abs_u": np.max(np.abs(traj.u), axis=0).tolist(),
        "u_max": None if u_max is None else np.atleast_1d(np.asarray(u_max, float)).tolist(),
        "final_error_norm": float(np.linalg.norm(err[-1])),
        "rms": np.sqrt(np.mean(err**2, axis=0)).tolist(),
        "updates": int(traj.updates.size),
        "min_inter_update": float(np.min(gaps)) if gaps.size else None,
        "diverged": traj.diverged,
    }
    return out
