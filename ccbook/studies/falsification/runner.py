"""Integrate every run of a scenario table together: the case's engine (Euler) or an RK4 reference.

A hook's :class:`ccbook.loops.model.BatchModel` runs through the compiled batch loop
(:func:`ccbook.loops.batch.attack`): the same scheme, with the case's own plant and law kernels. The
numpy loop below remains for the hooks that still return a :class:`ccbook.sim.batch.BatchModel`.

``engine``: explicit Euler with the case's step dt, the law called once per step and held over it,
w evaluated at the start of the step: the scheme of :func:`ccbook.sim.engine.simulate`, on arrays.
``reference``: the same law at the same instants, the plant integrated by classical RK4 with ten
sub-steps of dt/10 (w held over each sub-step), every sub-step checked. The two share no code but
the right-hand side. A law with a ``jump`` (a state that restarts, :mod:`ccbook.sim.batch`) has it
applied before the law at every step, and the restarted state is checked too; the model's further
``checks`` are tracked like the constraints.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.loops.batch import Attack, attack
from ccbook.loops.model import BatchModel as LoopModel
from ccbook.sim.batch import BatchModel
from ccbook.sim.kernels import KernelPlant, PythonPlant, compiled, part
from ccbook.studies.falsification.scenarios import Disturbance, Scenarios

__all__ = ["Outcome", "integrate", "MAX_WORK"]

#: Largest runs × steps × sub-steps one call may take (bounded before work starts).
MAX_WORK = 4e9
_BLOW_UP = 1e8


@dataclass(frozen=True)
class Outcome:
    """What one batch of runs reached, per run (arrays of shape (runs,)).

    The largest xᵀRx, max_i b_i x and max_j |u_j|/u_max,j over the horizon, the smallest interval
    between two updates (inf without updates), and whether the state blew up (|x| > 1e8 or not
    finite; the run is frozen there), the time ``peak`` at which xᵀRx was largest, and the largest
    value of each of the model's further ``checks`` (name → (runs,)).
    """

    level: np.ndarray
    constraint: np.ndarray
    input: np.ndarray
    gap: np.ndarray
    diverged: np.ndarray
    peak: np.ndarray
    extra: dict = field(default_factory=dict)


def integrate(
    model: BatchModel, sc: Scenarios, dt: float | None = None, *, method: str = "euler", t_final=None
) -> Outcome:
    """Run every row of ``sc`` on ``model`` (module notes); ``dt`` and ``t_final`` default to the case's."""
    if method not in ("euler", "rk4"):
        raise InvalidInput("method", method, "must be 'euler' or 'rk4'")
    dt = float(model.dt if dt is None else dt)
    steps = int(round((model.t_final if t_final is None else t_final) / dt))
    sub = 10 if method == "rk4" else 1
    runs = sc.index.size
    if runs * steps * sub > MAX_WORK:
        raise InvalidInput("runs", runs, f"runs × steps × sub-steps exceeds {MAX_WORK:.0e}: use fewer runs")
    if isinstance(model, LoopModel):
        return _compiled(model, sc, dt, steps, sub)
    X = sc.X0.astype(float).copy()
    law = model.controller(runs, dt)
    law.reset(X)
    w = Disturbance(model, sc)
    theta, rhs, u_max = sc.theta, model.rhs, np.asarray(model.u_max, dtype=float)
    b = np.asarray(model.b, dtype=float).T
    level = model.level(X)
    peak = np.zeros(runs)
    cons = X @ b  # running maxima per face and per input: reduced over faces once, at the end
    inp = np.zeros((runs, u_max.size))
    gap, last = np.full(runs, np.inf), np.full(runs, -np.inf)
    diverged = np.zeros(runs, dtype=bool)
    checks = dict(model.checks)
    extra = {kind: f(X) for kind, f in checks.items()}
    jump = getattr(law, "jump", None)
    h = dt / sub
    for k in range(steps):
        t = k * dt
        if jump is not None and (restarted := jump(t, X)) is not None:
            X = restarted
            now = model.level(X)
            peak[now > level] = t
            np.maximum(level, now, out=level)
            np.maximum(cons, X @ b, out=cons)
            for kind, f in checks.items():
                np.maximum(extra[kind], f(X), out=extra[kind])
        U = law(t, X)
        updated = getattr(law, "updated", None)
        if updated is not None and updated.any():
            gap[updated] = np.minimum(gap[updated], t - last[updated])
            last[updated] = t
        np.maximum(inp, np.abs(U) / u_max, out=inp)
        for j in range(sub):
            W = w(t + j * h, X)
            if sub == 1:
                X_new = X + dt * rhs(X, U, W, theta)
            else:
                k1 = rhs(X, U, W, theta)
                k2 = rhs(X + 0.5 * h * k1, U, W, theta)
                k3 = rhs(X + 0.5 * h * k2, U, W, theta)
                k4 = rhs(X + h * k3, U, W, theta)
                X_new = X + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            if not np.abs(X_new).max() < _BLOW_UP:  # also catches NaN
                bad = ~np.all(np.abs(X_new) < _BLOW_UP, axis=1)
                diverged |= bad
                X_new[bad] = X[bad]
            X = X_new
            now = model.level(X)
            peak[now > level] = t + (j + 1) * h
            np.maximum(level, now, out=level)
            np.maximum(cons, X @ b, out=cons)
            for kind, f in checks.items():
                np.maximum(extra[kind], f(X), out=extra[kind])
    top = cons.max(axis=1) if cons.shape[1] else np.full(runs, -np.inf)
    return Outcome(level, top, inp.max(axis=1), gap, diverged, peak, extra)


def _compiled(model: LoopModel, sc: Scenarios, dt: float, steps: int, sub: int) -> Outcome:
    """The runs of ``sc`` through the compiled batch loop (module notes)."""
    law = model.law(dt)
    plants = tuple(p.kernel if isinstance(p, KernelPlant) else PythonPlant(p) for p in model.plants)
    offset = np.zeros(model.q) if model.w_offset is None else model.w_offset
    table = Attack(
        np.ascontiguousarray(sc.plant, dtype=np.int64),
        np.ascontiguousarray(sc.dist, dtype=np.int64),
        np.ascontiguousarray(sc.sign0, dtype=float),
        np.ascontiguousarray(sc.switch, dtype=float),
        np.ascontiguousarray(sc.omega, dtype=float),
        np.ascontiguousarray(sc.phase, dtype=float),
        np.ascontiguousarray(model.w_bound, dtype=float),
        np.ascontiguousarray(offset, dtype=float),
    )
    sizes = (law.p, model.q, len(law.signal_names), len(model.checks), law.state_size)
    fast = compiled(law) and all(isinstance(p, KernelPlant) for p in model.plants)
    out = attack(
        plants, part(law), model.monitor, table, sc.X0,
        steps=steps, dt=dt, substeps=sub, rk4=sub > 1, sizes=sizes, compiled=fast,
    )  # fmt: skip
    extra = {name: out.extra[:, i] for i, name in enumerate(model.checks)}
    return Outcome(out.level, out.constraint, out.input, out.gap, out.diverged, out.peak, extra)
