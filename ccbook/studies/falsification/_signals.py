"""One run's disturbance as a function of time, for the references that integrate by ``solve_ivp``.

The compiled batch loop (:mod:`ccbook.loops._batch`) evaluates the disturbance of run r at the start of
each sub-step and flips a bang-bang sign as its switching instants pass. An adaptive integrator asks
for w at any instant, forwards and backwards, so here w is a pure function of (t, x): the same kinds
and numbers (:data:`~ccbook.studies.falsification._scenarios.DIST_KINDS`), the bang-bang sign at t
being sign0 · (−1)^(number of switching instants ≤ t), and the switching instants returned as
``breaks``, where the integration restarts (w jumps there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ccbook.loops._model import BatchModel
from ccbook.sim._kernels import python
from ccbook.studies.falsification._scenarios import DIST_KINDS, Scenarios

__all__ = ["RunSignal", "run_signal"]

_BANG, _GREEDY, _SINE = (DIST_KINDS.index(k) for k in ("bang-bang", "greedy", "sinusoid"))


@dataclass(frozen=True)
class RunSignal:
    """w(t, x) = offset + bound ⊙ s(t, x) of one run (module notes); ``breaks`` its jump instants."""

    kind: int
    bound: np.ndarray
    offset: np.ndarray
    sign0: np.ndarray
    switch: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    monitor: tuple
    signals: int

    @property
    def breaks(self) -> np.ndarray:
        """The instants where w jumps (bang-bang switches), sorted (empty for the other kinds)."""
        return np.unique(self.switch.ravel()) if self.kind == _BANG else np.zeros(0)

    def __call__(self, t: float, x) -> np.ndarray:
        """W at (t, x), shape (q,)."""
        if self.kind == _SINE:
            s = np.array([math.sin(o * t + p) for o, p in zip(self.omega, self.phase)])
        elif self.kind == _GREEDY:
            g = np.zeros(self.bound.size)
            python(type(self.monitor).greedy)(self.monitor, float(t), x, np.zeros(self.signals), g)
            s = np.where(g == 0.0, 1.0, g)
        elif self.kind == _BANG:
            flips = np.sum(self.switch <= t, axis=1)
            s = self.sign0 * np.where(flips % 2 == 0, 1.0, -1.0)
        else:
            s = self.sign0
        return self.offset + self.bound * s


def run_signal(model: BatchModel, sc: Scenarios, row: int, signals: int = 0) -> RunSignal:
    """The disturbance of row ``row`` of ``sc`` on ``model``; ``signals``: the law's signal count."""
    offset = np.zeros(model.q) if model.w_offset is None else np.asarray(model.w_offset, float)
    return RunSignal(
        int(sc.dist[row]),
        np.asarray(model.w_bound, float),
        offset,
        sc.sign0[row].astype(float),
        sc.switch[row],
        sc.omega[row],
        sc.phase[row],
        model.monitor,
        int(signals),
    )
