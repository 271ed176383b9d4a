"""One closed-loop run: the one place that chooses the compiled loop or the plain Python engine.

A law with a part that cannot be compiled but does not depend on the run (chapter 4's MPC: the
controller measures nothing) has ``prepare(t_final, dt)``: it is called before the compiled loop starts,
to compute that part for the horizon; the loop then replays it as data.
"""

from __future__ import annotations

from ccbook._validation import as_positive, as_vector
from ccbook.errors import InvalidInput
from ccbook.limits import check_steps
from ccbook.loops._compiled import Horizon, Sizes, closed_loop
from ccbook.loops._trajectory import kernel_trajectory
from ccbook.sim import _engine as engine
from ccbook.sim._disturbances import Zero
from ccbook.sim._kernels import KernelDisturbance, KernelPlant, compiled

__all__ = ["simulate", "compiled_path"]


def compiled_path(plant, controller, disturbance=None) -> bool:
    """Whether the run goes through the compiled loop: plant, law and disturbance all carry kernels."""
    return (
        isinstance(plant, KernelPlant)
        and compiled(controller)
        and (disturbance is None or isinstance(disturbance, KernelDisturbance))
    )


def simulate(
    plant,
    controller,
    x0,
    *,
    t_final: float,
    dt: float = 1e-3,
    disturbance=None,
    method: str = "euler",
) -> engine.Trajectory:
    """Simulate ẋ = f(t, x, u, w) in closed loop with a fixed step, compiled where it can be.

    The arguments, the result and the errors are those of :func:`ccbook.sim._engine.simulate`, which
    runs the loop in plain Python and is used when some object has no kernel (:func:`compiled_path`);
    otherwise the compiled loop of :mod:`ccbook.loops._compiled` runs the same steps (after the law's
    ``prepare(t_final, dt)``, if it has one: module notes).

    Examples
    --------
    >>> import numpy as np
    >>> from ccbook import Linear, LinearPlant, simulate
    >>> plant = LinearPlant(np.array([[0.0, 1.0], [-1.0, -1.0]]), np.array([[0.0], [1.0]]))
    >>> traj = simulate(plant, Linear([[0.0, 0.0]]), [1.0, 0.0], t_final=10.0, dt=1e-2)
    >>> traj.x.shape, bool(np.linalg.norm(traj.x[-1]) < 0.05)
    ((1001, 2), True)
    """
    engine.check_loop(plant, controller, disturbance)
    if not compiled_path(plant, controller, disturbance):
        return engine.simulate(
            plant, controller, x0, t_final=t_final, dt=dt, disturbance=disturbance, method=method
        )
    x = as_vector("x0", x0, plant.n)
    dt = as_positive("dt", dt)
    t_final = as_positive("t_final", t_final)
    if method not in ("euler", "rk4"):
        raise InvalidInput("method", method, "must be 'euler' or 'rk4'")
    check_steps(t_final, dt)
    period = getattr(controller, "h", None)
    if isinstance(period, float | int) and period > 0:
        check_steps(t_final, float(period), "h")
    w = Zero(plant.q) if disturbance is None else disturbance
    _check_sizes(plant, controller, w)
    prepare = getattr(controller, "prepare", None)
    if prepare is not None:
        prepare(t_final, dt)
    horizon = Horizon(int(round(t_final / dt)), dt, rk4=method == "rk4")
    sizes = Sizes(controller.p, w.q, len(controller.signal_names), controller.state_size)
    count, diverged, trace = closed_loop(plant.kernel, controller.kernel, w.kernel, x, horizon, sizes)
    return kernel_trajectory(trace, dt, count, controller.signal_names, diverged)


def _check_sizes(plant, controller, w) -> None:
    """The law's input and the disturbance fit the plant (before any step)."""
    if controller.p != plant.p:
        raise InvalidInput(
            "controller", controller.p, f"must return {plant.p} value(s) for this plant (n = {plant.n})"
        )
    if w.q != plant.q:
        raise InvalidInput(
            "disturbance", w.q, f"must return {plant.q} value(s) for this plant (n = {plant.n})"
        )
