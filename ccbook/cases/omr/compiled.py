"""The compiled closed loop of case ``omr``: the robot (91a) under three ISM laws (14), section 6.4.

The fast path of :meth:`ccbook.cases.omr.OmrCase.run` when the controller and the disturbance are the
case's own: the plant kernel of :mod:`ccbook.sim.omr_kernel` and the law step of
:mod:`ccbook.methods.ism.law_kernel` joined in one ``numba.njit(cache=True)`` explicit-Euler loop. It
returns the same :class:`~ccbook.sim.engine.Trajectory` as :func:`ccbook.sim.engine.simulate` on the
reference objects (:class:`~ccbook.sim.omr.OmrPlant`, a :class:`~ccbook.sim.decoupled.Decoupled` of
three :class:`~ccbook.methods.ism.law.IsmController`, :class:`~ccbook.sim.omr.OmrPerturbation`):
the same samples, inputs, perturbations, signals and divergence rule (|x| ≥ 1e8 or NaN, tested
every 64 steps, the run stopping there). ``tests/cases/omr/test_compiled.py`` checks the agreement.

Notes
-----
numba's cache lives beside the modules (``__pycache__``); a notebook kernel that restarts loads the
compiled loop instead of compiling it again. numba keys the cache of :func:`_loop` on this file only:
after editing a kernel in ``omr_kernel.py`` or ``law_kernel.py``, touch this file too.
"""

from __future__ import annotations

import numba
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.limits import check_steps
from ccbook.methods.ism.law_kernel import ism_start, ism_step
from ccbook.sim.engine import Trajectory
from ccbook.sim.kernel_trajectory import kernel_trajectory
from ccbook.sim.omr import AXES, OmrPerturbation, OmrPlant
from ccbook.sim.omr_kernel import omr_rhs, perturbation, plant_arrays
from ccbook.validation import as_positive, as_vector

__all__ = ["SIGNALS", "run_compiled", "compile_loop"]

_BLOW_UP = 1e8
#: The recorded signals, in the order of ``Decoupled`` over the axes ``AXES``.
SIGNALS = tuple(f"{key}[{axis}]" for axis in AXES for key in ("s", "u_0", "u_I"))


@numba.njit(cache=True)
def _loop(x0, steps, dt, coef, ref, ref_terms, w_terms, w_scale, laws, X, U, W, S):
    """Euler steps of the closed loop into X (steps+1, 9), U, W (steps+1, 3), S (steps+1, 9).

    Returns the number of samples written and whether the run stopped on a divergence.
    """
    x = x0.copy()
    X[0] = x
    gz0 = np.empty(3)
    integral = np.zeros(3)
    for j in range(3):
        gz0[j] = ism_start(x[3 * j : 3 * j + 3], laws[j])
    u = np.empty(3)
    w = np.empty(3)
    d = np.empty(9)
    for k in range(steps):
        t = k * dt
        for j in range(3):
            u[j], s, u0, ui, integral[j] = ism_step(x[3 * j : 3 * j + 3], laws[j], gz0[j], integral[j])
            S[k, 3 * j] = s
            S[k, 3 * j + 1] = u0
            S[k, 3 * j + 2] = ui
        perturbation(t, w_terms, w_scale, w)
        omr_rhs(t, x, u, w, coef, ref, ref_terms, d)
        for i in range(9):
            x[i] = x[i] + dt * d[i]
        U[k] = u
        W[k] = w
        X[k + 1] = x
        if k % 64 == 0:
            for i in range(9):
                if not abs(x[i]) < _BLOW_UP:
                    return k + 2, True
    return steps + 1, False


def run_compiled(
    plant: OmrPlant, laws, x0, *, t_final: float, dt: float, disturbance: OmrPerturbation, record: bool = True
) -> Trajectory:
    """One run of the OMR closed loop through the compiled loop.

    Parameters
    ----------
    plant : OmrPlant
        With :class:`~ccbook.sim.omr.TanhSteps` references.
    laws : ndarray, shape (3, 19)
        One row of :func:`ccbook.methods.ism.law_kernel.ism_coefficients` per axis (x, y, θ), each law
        seeing its block z_j = (q_j, q̇_j, x_rj) of (94).
    x0 : array_like, shape (9,)
    t_final, dt : float
        As in :func:`ccbook.sim.engine.simulate` (``round(t_final / dt) + 1`` samples).
    disturbance : OmrPerturbation
    record : bool
        Return the signals ``s[j]``, ``u_0[j]``, ``u_I[j]`` (``SIGNALS``), as ``Decoupled(record=True)``.

    Returns
    -------
    Trajectory
        ``updates`` holds every step's instant (the laws send a value at each step).

    Raises
    ------
    InvalidInput
        Before any step: a bad x0, dt or t_final, or more than ``ccbook.limits.MAX_STEPS`` steps.
    """
    x = as_vector("x0", x0, plant.n)
    dt = as_positive("dt", dt)
    t_final = as_positive("t_final", t_final)
    check_steps(t_final, dt)
    steps = int(round(t_final / dt))
    arrays = plant_arrays(plant, disturbance)
    laws = np.ascontiguousarray(laws, dtype=float)
    if laws.shape != (3, 19) or not np.all(np.isfinite(laws)):  # the loop indexes without bounds checks
        raise InvalidInput("laws", laws.shape, "needs three finite rows of ism_coefficients for N = 3")
    X = np.empty((steps + 1, 9))
    U, W, S = np.empty((steps + 1, 3)), np.empty((steps + 1, 3)), np.empty((steps + 1, 9))
    count, diverged = _loop(x, steps, dt, *arrays, laws, X, U, W, S)
    return kernel_trajectory(dt, count, X, U, W, S, SIGNALS if record else (), None, diverged)


def compile_loop() -> None:
    """Compile :func:`_loop` (or load it from numba's cache) for the argument types of a run."""
    rows9, rows3 = np.zeros((2, 9)), np.zeros((2, 3))
    arrays = (np.zeros(11), np.zeros((3, 3)), np.zeros((3, 1, 2)), np.zeros((3, 4)), 0.0)
    _loop(np.zeros(9), 1, 1e-3, *arrays, np.ones((3, 19)), rows9, rows3, rows3.copy(), rows9.copy())
