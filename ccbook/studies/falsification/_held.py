"""The independent reference of the sampled laws: ``solve_ivp`` between the instants the input changes.

The engine (explicit Euler at dt) and the RK4 reference (ten sub-steps of dt/10) of :mod:`._runner`
share the compiled batch loop. For a sampled (event-triggered) law this module integrates a share of
the runs a third way, in plain Python and with nothing of that loop: the law is called at the same
instants t_k = k dt (its kernel's ``step``, in plain Python, on the state at t_k), and between two
instants where its output changes the plant (its kernel's ``rhs``) is integrated with the input held
by ``solve_ivp`` (DOP853, rtol 1e-10, atol 1e-12, with dense output to read the state at the t_k in
between, restarted where w jumps), w being the run's disturbance as a function of time
(:mod:`._signals`, evaluated continuously, not held over a step). The monitor reads the level, the
constraint and the further checks at every t_k and at the solver's own steps, and the input at
every law call; the updates closer than h_min are measured as in the engine. Each run is bounded by
:data:`MAX_EVALUATIONS` right-hand-side evaluations (a run that spends them is reported with the
limit named, and undecided). A law that restarts the plant's state (``jump``, chapter 4) is not
covered.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ccbook.loops._compiled import BLOW_UP
from ccbook.loops._model import BatchModel
from ccbook.sim._kernels import part, python
from ccbook.studies.falsification._scenarios import Scenarios
from ccbook.studies.falsification._signals import run_signal
from ccbook.studies.falsification._sliding import ATOL, RTOL, observe

__all__ = ["HeldRun", "held_input", "held_report", "covers", "MAX_EVALUATIONS", "CHUNK"]

#: Right-hand-side evaluations one run may take.
MAX_EVALUATIONS = 200_000
#: Longest stretch [s] integrated at once while the input is held (the dense output covers it); a
#: stretch starts at one step after a change of u and doubles while u stays held.
CHUNK = 0.5


@dataclass(frozen=True)
class HeldRun:
    """What one run reached: level, constraint, input ratio, the further checks, the smallest gap.

    Also the right-hand-side ``evaluations``, the ``error`` that stopped it (None), whether it
    ``diverged`` and the instant ``peak`` [s] of its largest level (0: at the start).
    """

    level: float
    constraint: float
    input: float
    extra: tuple
    gap: float
    evaluations: int
    error: str | None
    diverged: bool = False
    peak: float = 0.0


def covers(model: BatchModel) -> bool:
    """Whether ``model`` has a sampled law this reference integrates (an ``h_min``, no ``jump``)."""
    return model.h_min is not None and not hasattr(type(part(model.law(model.dt))), "jump")


class _Loop:
    """The plant with the held input u and the run's w(t, x), counting its evaluations."""

    def __init__(self, model, sc, row, signals):
        self.plant = model.plants[int(sc.plant[row])]
        kernel = getattr(self.plant, "kernel", None)  # a user's f (RhsPlant) has none: it is called as it is
        self.rhs = None if kernel is None else python(type(kernel).rhs)
        self.w = run_signal(model, sc, row, signals)
        self.n, self.count, self.u = model.n, 0, None

    def __call__(self, t, x):
        self.count += 1
        if self.count > MAX_EVALUATIONS:
            raise _Budget
        if self.rhs is None:
            return np.asarray(self.plant(float(t), x, self.u, self.w(t, x)), dtype=float)
        dx = np.empty(self.n)
        self.rhs(self.plant.kernel, float(t), x, self.u, self.w(t, x), dx)
        return dx


class _Budget(Exception):
    """The evaluation budget of one run is spent."""


def held_input(model: BatchModel, sc: Scenarios, row: int) -> HeldRun:
    """Integrate row ``row`` of ``sc`` over the model's horizon (module notes).

    Parameters
    ----------
    model : BatchModel
        A model this reference covers (:func:`covers`).
    sc : Scenarios
        The scenario table; ``row`` the run.

    Returns
    -------
    HeldRun
    """
    law = _Law(model)
    loop = _Loop(model, sc, row, law.m)
    steps = int(round(model.t_final / model.dt))
    x, k, top, error, diverged = sc.X0[row].astype(float), 0, None, None, False
    law.call(model, 0.0, x)
    reach = 1  # steps integrated at once: doubled while u stays held, reset where it changes
    while k < steps:
        loop.u = law.u.copy()
        end = min(steps, k + reach)
        after = loop.w.breaks[(loop.w.breaks > k * model.dt) & (loop.w.breaks < end * model.dt)]
        end = min(end, int(np.ceil(after[0] / model.dt))) if after.size else end
        span = (k * model.dt, end * model.dt)
        try:
            sol = solve_ivp(loop, span, x, "DOP853", rtol=RTOL, atol=ATOL, dense_output=True, events=_blow_up)
        except _Budget:
            error = (
                f"MAX_EVALUATIONS = {MAX_EVALUATIONS} right-hand-side evaluations spent before {span[1]:g} s"
            )
            break
        if sol.status != 0:  # blew up (the event) or failed: diverged, as the engine marks it
            diverged = True
            break
        start = k
        k, x, top = _segment(model, law, sol, (k, end, steps), top)
        reach = min(max(1, int(CHUNK / model.dt)), 2 * (k - start) if k == end else k - start)
    level, constraint, ratio, *extra = top if top is not None else [np.nan] * (3 + len(model.checks))
    level = np.inf if diverged else level
    return HeldRun(level, constraint, ratio, tuple(extra), law.gap, loop.count, error, diverged, law.peak[1])


def _blow_up(t, x):
    """Zero where the state leaves |x_i| < 1e8 (the engine's divergence), or is not finite."""
    top = float(np.max(np.abs(x)))
    return BLOW_UP - top if np.isfinite(top) else -1.0


_blow_up.terminal = True


class _Law:
    """The sampled law in plain Python: its state, held output, largest input ratio, smallest gap."""

    def __init__(self, model):
        controller = model.law(model.dt)
        self.kern = part(controller)
        self.step, self.input = python(type(self.kern).step), python(type(model.monitor).input)
        self.m = len(controller.signal_names)
        self.state = np.zeros(controller.state_size)
        python(type(self.kern).reset)(self.kern, self.state)
        self.u, self.sig = np.zeros(controller.p), np.zeros(self.m)
        self.last, self.gap, self.ratio = -np.inf, np.inf, 0.0
        self.peak = (-np.inf, 0.0)  # the largest level and its instant

    def call(self, model, t, x) -> bool:
        """The law at (t, x); whether its output changed."""
        before = self.u.copy()
        if self.step(self.kern, self.state, float(t), np.ascontiguousarray(x), self.u, self.sig):
            self.gap, self.last = min(self.gap, t - self.last), t
        self.ratio = max(self.ratio, self.input(model.monitor, self.u, self.sig))
        return not np.array_equal(before, self.u)


def _segment(model, law, sol, where, top):
    """The t_j of [t_k, t_end] read off ``sol``, the law called at each, up to the first change of u.

    ``where`` = (k, end, steps): the segment's first and last step and the horizon's step count.
    """
    k, end, steps = where
    times = np.arange(k + 1, end + 1) * model.dt
    points = sol.sol(times).T
    stop = len(times) - 1
    for j in range(len(times)):
        if k + j + 1 < steps and law.call(model, times[j], points[j]):
            stop = j
            break
    seen = np.vstack([points[: stop + 1], sol.y.T[sol.t <= times[stop]]])
    when = np.concatenate([times[: stop + 1], sol.t[sol.t <= times[stop]]])
    obs = observe(model, when, seen)
    now = np.concatenate([[obs[:, 0].max(), obs[:, 1].max(), law.ratio], obs[:, 2:].max(axis=0)])
    top = now if top is None else np.maximum(top, now)
    i = int(np.argmax(obs[:, 0]))
    if obs[i, 0] > law.peak[0]:
        law.peak = (float(obs[i, 0]), float(when[i]))
    return k + stop + 1, points[stop].copy(), top


def held_report(model: BatchModel, sc: Scenarios, rows, levels: dict) -> dict:
    """The reference on ``rows`` of ``sc``, its violations and its levels beside the other integrators'.

    Parameters
    ----------
    model : BatchModel
        A model :func:`covers`.
    sc : Scenarios
        All runs; ``rows`` (k,) those to integrate.
    levels : dict
        Integrator label → {run index: the largest level it found}, to compare with.

    Returns
    -------
    dict
        ``integrator``, ``runs``, ``violations`` (kind → count, as the engine's, unrefined),
        ``undecided`` (runs that spent their budget), ``compared`` (per run: the levels of every
        integrator, the constraint, input ratio and smallest gap here) and ``largest_level_difference``
        (label → max |level here − level there|).
    """
    tol = 1e-9
    runs = [(int(r), held_input(model, sc, int(r))) for r in rows]
    done = [(r, run) for r, run in runs if run.error is None]
    kinds = {"level": [], "state": [], "input": [], **{c: [] for c in model.checks}}
    for _, run in done:
        for kind, value in zip(kinds, (run.level, run.constraint, run.input, *run.extra)):
            kinds[kind].append(value > 1.0 + tol)
    violations = {k: int(np.sum(v)) for k, v in kinds.items()}
    violations["h_min"] = int(sum(run.gap < model.h_min * (1 - tol) for _, run in done))
    violations["diverged"] = int(sum(run.diverged for _, run in done))
    compared, differences = [], {label: 0.0 for label in levels}
    for r, run in runs:
        index = int(sc.index[r])
        there = {label: float(table[index]) for label, table in levels.items() if index in table}
        for label, value in there.items():
            if run.error is None:
                differences[label] = max(differences[label], abs(run.level - value))
        compared.append(
            {
                "id": sc.describe(r)["id"],
                "level": float(run.level) if np.isfinite(run.level) else None,
                "diverged": run.diverged,
                "peak_time": run.peak,
                **{f"level_{label}": value for label, value in there.items()},
                "constraint": float(run.constraint) if np.isfinite(run.constraint) else None,
                "input": run.input,
                "gap": run.gap if np.isfinite(run.gap) else None,
                "evaluations": run.evaluations,
                "error": run.error,
            }
        )
    return {
        "integrator": "solve_ivp DOP853 (rtol 1e-10) with the input held between the law's instants",
        "runs": len(runs),
        "violations": violations,
        "undecided": len(runs) - len(done),
        "compared": compared,
        "largest_level_difference": differences,
    }
