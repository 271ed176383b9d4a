"""Integrate every run of a scenario table together: the case's engine (Euler) or an RK4 reference.

A hook's :class:`ccbook.loops._model.BatchModel` runs through the compiled batch loop
(:func:`ccbook.loops._batch.attack`) with the case's own plant and law kernels, the same code the
case's simulations run.

``engine``: explicit Euler with the case's step dt, the law called once per step and held over it,
w evaluated at the start of the step: the scheme of :func:`ccbook.sim._engine.simulate`.
``reference``: the same law at the same instants, the plant integrated by classical RK4 with ten
sub-steps of dt/10 (w held over each sub-step), every sub-step checked. A law with a ``jump`` (a
state that restarts, the interval predictor of chapter 4) has it applied before the law at every
step, and the restarted state is checked too; the model's further ``checks`` are tracked like the
constraints.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.loops._batch import Attack, Loop, attack
from ccbook.loops._compiled import Horizon, Sizes
from ccbook.loops._model import BatchModel
from ccbook.sim._kernels import KernelPlant, PythonPlant, compiled, part

if TYPE_CHECKING:  # the scenarios call integrate() to aim their starts
    from ccbook.studies.falsification._scenarios import Scenarios

__all__ = ["Outcome", "integrate", "check_work", "MAX_WORK"]

#: Largest runs × steps × sub-steps one call may take (bounded before work starts).
MAX_WORK = 4e9


@dataclass(frozen=True)
class Outcome:
    """What one batch of runs reached, per run (arrays of shape (runs,)).

    The largest xᵀRx, max_i b_i x and max_j |u_j|/u_max,j over the horizon, the smallest interval
    between two updates (inf without updates), and whether the state blew up (|x| > 1e8 or not
    finite; the run is frozen there), the time ``peak`` (since the run's start) at which xᵀRx was
    largest, and the largest value of each of the model's further ``checks`` (name → (runs,)).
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
    check_work(runs, steps, sub)
    return _compiled(model, sc, dt, steps, sub)


def check_work(runs: int, steps: int, substeps: int) -> None:
    """Refuse ``runs`` runs of ``steps`` steps of ``substeps`` sub-steps beyond :data:`MAX_WORK`.

    Parameters
    ----------
    runs, steps, substeps : int
        The runs asked for, the steps t_final / dt of each, the sub-steps of each step.
    """
    if runs * steps * substeps > MAX_WORK:
        raise InvalidInput(
            "runs", runs, f"× {steps} steps × {substeps} sub-steps exceeds {MAX_WORK:.0e}: use fewer runs"
        )


def _compiled(model: BatchModel, sc: Scenarios, dt: float, steps: int, sub: int) -> Outcome:
    """The runs of ``sc`` through the compiled batch loop (module notes)."""
    law = model.law(dt)
    plants = tuple(p.kernel if isinstance(p, KernelPlant) else PythonPlant(p) for p in model.plants)
    offset = np.zeros(model.q) if model.w_offset is None else model.w_offset
    table = Attack(
        np.ascontiguousarray(sc.X0, dtype=float),
        np.ascontiguousarray(sc.plant, dtype=np.int64),
        np.ascontiguousarray(sc.dist, dtype=np.int64),
        np.ascontiguousarray(sc.sign0, dtype=float),
        np.ascontiguousarray(sc.switch, dtype=float),
        np.ascontiguousarray(sc.omega, dtype=float),
        np.ascontiguousarray(sc.phase, dtype=float),
        np.ascontiguousarray(model.w_bound, dtype=float),
        np.ascontiguousarray(offset, dtype=float),
        np.ascontiguousarray(sc.t0, dtype=float),
    )
    sizes = Sizes(law.p, model.q, len(law.signal_names), law.state_size, len(model.checks))
    fast = compiled(law) and all(isinstance(p, KernelPlant) for p in model.plants)
    horizon = Horizon(steps, dt, sub, sub > 1)
    out = attack(Loop(plants, part(law), model.monitor), table, horizon, sizes, compiled=fast)
    extra = {name: out.extra[:, i] for i, name in enumerate(model.checks)}
    return Outcome(out.level, out.constraint, out.input, out.gap, out.diverged, out.peak, extra)
