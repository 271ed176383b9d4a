"""The ideal-sliding reference of the integral sliding-mode laws: chattering or a real exit.

A fixed-step run of the discontinuous ISM law (14), u = σ(Kz) + u_I with u_I = −ρ(z) sign(s), chatters
about s = 0 and can overshoot a level set by O(dt). What the certificate (Theorem 1) speaks about is
the ideal sliding motion, s ≡ 0 from t = 0 on: there u_I is the **equivalent control** u_eq, the value
for which ṡ = 0, and the closed loop is

    ż = f(t, z, σ(Kz) + u_eq, w(t, z)),   G f(t, z, σ(Kz) + u_eq, w) = GĀz + GB̄σ(Kz) + GFr    (17)

with f the case's own plant (its kernel's ``rhs``, in plain Python) and K, G, GĀ, GB̄, GFr, σ and ρ
the law's own numbers (:class:`~ccbook.methods.ism._law.IsmLaw`, or one per block in a
:class:`~ccbook.sim._decoupled.DecoupledLaw`). f is affine in u while the actuator does not saturate,
so u_eq solves a p × p linear system whose matrix is read off f itself (one evaluation per input,
a step towards u = 0). :func:`ideal_sliding` integrates this loop with ``solve_ivp`` (DOP853,
rtol 1e-10, atol 1e-12, restarted at each jump of w, at most :data:`MAX_EVALUATIONS` evaluations) and
reports the largest level and constraint on the dt grid and at the solver's steps, and whether the
sliding motion exists all along (Filippov: |u_eq,j| ≤ ρ_j(z), the ISM's gain, and f reaches the
equivalent control, i.e. the actuator does not saturate: the residual of (17) stays ≈ 0). An excess of
the fixed-step run is chattering when this motion exists and stays in the certified set; otherwise
it stays a violation.

Only the discontinuous law (mode ``"ism"``) has this reference: the boundary layer of ``"ism-continuous"``
is a different law (its s is not 0), so its excesses are never dismissed by ideal sliding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ccbook.loops._model import BatchModel
from ccbook.methods.ism._law import IsmLaw
from ccbook.sim._decoupled import DecoupledLaw
from ccbook.sim._kernels import part, python
from ccbook.studies.falsification._scenarios import Scenarios
from ccbook.studies.falsification._signals import run_signal

__all__ = [
    "SlidingLaw",
    "sliding_law",
    "ideal_sliding",
    "SlidingRun",
    "observe",
    "MAX_EVALUATIONS",
    "RTOL",
    "ATOL",
]

#: Right-hand-side evaluations one ideal-sliding run may take.
MAX_EVALUATIONS = 400_000
RTOL, ATOL = 1e-10, 1e-12
_RESIDUAL = 1e-7


class _Budget(Exception):
    """The evaluation budget of one run is spent."""


@dataclass(frozen=True)
class SlidingLaw:
    """The ISM laws (14) of a loop, one per input: ``(offset, size, IsmLaw)`` on x[offset:offset + size]."""

    parts: tuple

    def equivalent(self, rhs, t, z, w):
        """σ(Kz) + u_eq at (t, z, w), the ratio max_j |u_eq,j|/ρ_j(z) and the relative residual of (17)."""
        p = len(self.parts)
        u0, target, rho = np.empty(p), np.empty(p), np.empty(p)
        for j, (o, n, law) in enumerate(self.parts):
            zb = z[o : o + n]
            v = float(np.dot(law.K, zb))
            u0[j] = min(max(v, -law.u0max), law.u0max)
            target[j] = float(np.dot(law.GA, zb)) + law.gb * u0[j] + law.gfr
            rho[j] = law.alpha + law.w_bar + law.c * float(np.linalg.norm(zb))
        base = self._sdot(rhs, t, z, u0, w)
        M = np.empty((p, p))
        for k in range(p):
            step = -1e-3 * max(1.0, abs(u0[k])) * (1.0 if u0[k] >= 0 else -1.0)
            du = u0.copy()
            du[k] += step
            M[:, k] = (self._sdot(rhs, t, z, du, w) - base) / step
        u_eq = np.linalg.solve(M, target - base)
        u = u0 + u_eq
        residual = self._sdot(rhs, t, z, u, w) - target
        scale = 1.0 + np.abs(target) + np.abs(base)
        return u, float(np.max(np.abs(u_eq) / rho)), float(np.max(np.abs(residual) / scale))

    def _sdot(self, rhs, t, z, u, w):
        """G_j f(t, z, u, w) on each part's block, shape (p,)."""
        dz = rhs(t, z, u, w)
        return np.array([float(np.dot(law.G, dz[o : o + n])) for o, n, law in self.parts])


def sliding_law(model: BatchModel) -> SlidingLaw | None:
    """The ISM laws of ``model``'s law (a discontinuous :class:`IsmLaw`, or a decoupled law of them).

    None for any other law (then there is no ideal-sliding reference).
    """
    kern = part(model.law(model.dt))
    if isinstance(kern, IsmLaw):
        parts = ((0, model.n, kern),)
    elif isinstance(kern, DecoupledLaw) and all(isinstance(k, IsmLaw) for k in kern.parts):
        blocks = kern.blocks
        parts = tuple((blocks[i], blocks[i + 1] - blocks[i], k) for i, k in enumerate(kern.parts))
        if any(kern.inputs[i] != i for i in range(len(parts))):
            return None
    else:
        return None
    if any(law.mode != 0 for _, _, law in parts):
        return None
    return SlidingLaw(parts)


@dataclass(frozen=True)
class SlidingRun:
    """One run in ideal sliding: the largest level and constraint, whether sliding exists, why not."""

    level: float
    constraint: float
    gain_ratio: float
    residual: float
    evaluations: int
    error: str | None

    @property
    def exists(self) -> bool:
        """Whether the sliding motion was integrated to the end and exists all along (module notes)."""
        return self.error is None and self.gain_ratio <= 1.0 and self.residual <= _RESIDUAL

    def report(self) -> dict:
        """JSON-ready."""
        return {
            "level": self.level,
            "constraint": self.constraint if np.isfinite(self.constraint) else None,
            "max_ueq_over_rho": self.gain_ratio,
            "residual": self.residual,
            "sliding_exists": self.exists,
            "evaluations": self.evaluations,
            "error": self.error,
        }


def ideal_sliding(model: BatchModel, law: SlidingLaw, sc: Scenarios, row: int, t_final: float) -> SlidingRun:
    """Integrate row ``row`` of ``sc`` in ideal sliding over [t0, t0 + t_final] (module notes; t0 its start).

    Parameters
    ----------
    model : BatchModel
        The attacked loop (its plants, monitor, dt).
    law : SlidingLaw
        Its ISM laws (:func:`sliding_law`).
    sc : Scenarios
        The scenario table; ``row`` the run.
    t_final : float
        The horizon [s] from the run's start.

    Returns
    -------
    SlidingRun
        With ``error`` naming :data:`MAX_EVALUATIONS` if the budget ran out (the run is then undecided).
    """
    plant = model.plants[int(sc.plant[row])]
    kern = getattr(plant, "kernel", None)
    step = python(type(kern).rhs) if kern is not None else None
    w_of = run_signal(model, sc, row)
    count, worst = [0], [0.0, 0.0]

    def f(t, z, u, w):
        dz = np.empty(model.n)
        if step is not None:
            step(kern, float(t), z, u, w, dz)
        else:
            dz[:] = plant(float(t), tuple(z), tuple(u), tuple(w))
        return dz

    def closed(t, z):
        count[0] += 1
        if count[0] > MAX_EVALUATIONS:
            raise _Budget
        w = w_of(t, z)
        u, ratio, residual = law.equivalent(f, t, z, w)
        worst[0], worst[1] = max(worst[0], ratio), max(worst[1], residual)
        return f(t, z, u, w)

    t0 = float(sc.t0[row])
    end = t0 + t_final
    edges = np.concatenate(([t0], w_of.breaks[(w_of.breaks > t0) & (w_of.breaks < end)], [end]))
    z = sc.X0[row].astype(float)
    level, constraint, error = -np.inf, -np.inf, None
    for a, b in zip(edges[:-1], edges[1:]):
        if b <= a:
            continue
        grid = np.arange(np.ceil(a / model.dt), np.floor(b / model.dt) + 1) * model.dt
        grid = grid[(grid >= a) & (grid <= b)]
        try:
            sol = solve_ivp(closed, (a, b), z, method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True)
        except _Budget:
            error = f"MAX_EVALUATIONS = {MAX_EVALUATIONS} right-hand-side evaluations spent before {b:g} s"
            break
        if not sol.success:
            error = f"solve_ivp stopped at t = {sol.t[-1]:g} s: {sol.message}"
            break
        times = np.concatenate([grid, sol.t])
        obs = observe(model, times, np.vstack([sol.sol(grid).T, sol.y.T]))
        level, constraint = max(level, float(obs[:, 0].max())), max(constraint, float(obs[:, 1].max()))
        z = sol.y[:, -1]
    return SlidingRun(level, constraint, worst[0], worst[1], count[0], error)


def observe(model: BatchModel, times, points) -> np.ndarray:
    """The monitor's checks of each state ``points[i]`` (k, n) at ``times[i]``, shape (k, 2 + e)."""
    check = python(type(model.monitor).checks)
    out = np.empty((len(times), 2 + len(model.checks)))
    for i, (t, x) in enumerate(zip(times, points)):
        check(model.monitor, float(t), np.ascontiguousarray(x), np.zeros(0), out[i])
    return out
