"""Shared LMI machinery: named LMIs, margins, solving, and the numpy re-check.

An LMI is written once, as a function ``build(v)`` of a mapping ``v`` from names to values. At
compile time ``v`` holds cvxpy Variables and Parameters and ``build`` returns a cvxpy expression;
after the solve the same function is called with plain numpy arrays, so the re-check
(:func:`ccbook.lmi._inequality.recheck`) evaluates exactly the matrix the solver saw, with numpy
alone. :func:`block`, :func:`he` and :func:`diag` (:mod:`ccbook.lmi._blocks`, re-exported here) work
on both kinds of value.

Margins
-------
A strict inequality F ≺ 0 is imposed as F ⪯ −margin·I (default margin 1e-6) and accepted by the
re-check only if λ_max(F) ≤ −margin/2 at the returned point. A non-strict one F ⪯ 0 is imposed as
F ⪯ −tighten·I (default 1e-7), so that rounding in the solver cannot push the returned point
outside, and accepted only if λ_max(F) ≤ 0. Every re-check reports λ_max per named LMI.

Re-solves
---------
The first Clarabel solve of a program goes through ``cvxpy.Problem.solve``, which compiles it; the
later ones take the compiled path of :mod:`ccbook.lmi._compiled`: the same numbers, without the work
cvxpy redoes per solve (for a small LMI several times Clarabel's own time). Other solvers, and a
solve given a keyword of ``Problem.solve`` itself (``verbose``, ``warm_start``, ...), always go
through cvxpy. Either way the solver's own time reaches :func:`ccbook.lmi._clock.solver_clock`.
"""

from __future__ import annotations

import threading
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import cvxpy as cp
import numpy as np

from ccbook.errors import CcbookError, InfeasibleDesign, InvalidInput
from ccbook.lmi._blocks import block, diag, diagonal, he, logdet
from ccbook.lmi._compiled import PROBLEM_KEYWORDS, ClarabelPath
from ccbook.lmi._inequality import DEFAULT_MARGIN, Lmi, recheck
from ccbook.lmi._record import Design, Margin, Solution
from ccbook.lmi._solvers import SCALE_HINT, check_solver, set_parameter, solver_options

__all__ = [
    "Lmi",
    "LmiProgram",
    "Solution",
    "block",
    "he",
    "diag",
    "diagonal",
    "recheck",
    "logdet",
    "Design",
    "Margin",
]

DEFAULT_TIGHTEN = 1e-7


class LmiProgram:
    """A cvxpy problem compiled once from named LMIs and re-solved with new Parameter values.

    Parameters
    ----------
    name : str
        Design name used in error messages.
    variables, parameters : mapping of name → cvxpy Variable / Parameter
    lmis : sequence of Lmi
    objective : callable, optional
        ``objective(v)`` returns a concave expression to maximise (feasibility problem if None).
    margin, tighten : float
        See the module notes.
    maximize_margin : bool
        For pure feasibility questions: impose the strict LMIs as G ⪯ −t·I with a variable
        t ≤ 1 and maximise t, so that the answer is the largest certified margin. A solver that
        calls an infeasible problem "optimal" then returns t ≤ 0, which the re-check rejects
        (strict LMIs pass only with λ_max ≤ −margin/2). The value is reported as ``values["t"]``.
    options : mapping of solver name → options, optional
        This program's solver options, on top of :data:`ccbook.lmi._solvers.SOLVER_DEFAULTS` and under
        those given to :meth:`solve`.

    Examples
    --------
    A Lyapunov certificate X ≻ I with He{XA} ≺ 0, re-checked with numpy after the solve:

    >>> import cvxpy as cp
    >>> import numpy as np
    >>> from ccbook import Lmi, LmiProgram, he
    >>> A = np.array([[-1.0, 2.0], [0.0, -3.0]])
    >>> lmis = [
    ...     Lmi("decrease", lambda v: he(v["X"] @ A)),
    ...     Lmi("X ⪰ I", lambda v: v["X"] - np.eye(2), strict=False, positive=True),
    ... ]
    >>> X = cp.Variable((2, 2), symmetric=True)
    >>> program = LmiProgram("lyapunov", {"X": X}, {}, lmis=lmis, objective=lambda v: -cp.trace(v["X"]))
    >>> solution = program.solve({})
    >>> solution.status, all(m.passed for m in solution.margins.values())
    ('optimal', True)
    """

    def __init__(
        self,
        name: str,
        variables: Mapping[str, cp.Variable],
        parameters: Mapping[str, cp.Parameter],
        *,
        lmis: Sequence[Lmi],
        objective: Callable[[Mapping[str, Any]], Any] | None = None,
        margin: float = DEFAULT_MARGIN,
        tighten: float = DEFAULT_TIGHTEN,
        maximize_margin: bool = False,
        options: Mapping[str, Mapping[str, Any]] | None = None,
    ):
        self.name = name
        self.options = {k.upper(): dict(v) for k, v in (options or {}).items()}
        self.variables = dict(variables)
        if maximize_margin:
            self.variables["t"] = cp.Variable(name="t")
        self.parameters = dict(parameters)
        self.lmis = tuple(lmis)
        self.margin = margin
        ns = {**self.variables, **self.parameters}
        constraints = []
        for lmi in self.lmis:
            G = lmi.normalized(ns)
            if not isinstance(G, cp.Expression):
                continue  # fixed by constants alone: only the re-check can judge it
            shift = tighten
            if lmi.strict:
                shift = ns["t"] if maximize_margin else margin
            if lmi.elementwise:
                constraints.append(G <= -shift)
            else:
                constraints.append(G << -shift * np.eye(G.shape[0]))
        if maximize_margin:
            constraints.append(ns["t"] <= 1.0)
            goal = cp.Maximize(ns["t"])
        else:
            goal = cp.Maximize(objective(ns)) if objective else cp.Minimize(0)
        self.problem = cp.Problem(goal, constraints)
        if self.parameters and not self.problem.is_dpp():
            raise CcbookError(f"{name}: the LMI program is not DPP; it would be rebuilt per solve")
        self._lock = threading.Lock()  # the cvxpy objects' values: a solve, a deferred objective
        self._clarabel_solves = 0
        self._compiled: ClarabelPath | bool | None = None  # None: not tried yet, False: not possible

    def solve(
        self,
        values: Mapping[str, Any],
        solver: str = "CLARABEL",
        require: bool = True,
        *,
        params: Mapping[str, Any] | None = None,
        hint: str | None = None,
        **options,
    ) -> Solution:
        """Set the Parameters, solve, re-check with numpy.

        Parameters
        ----------
        values : mapping
            A value for every Parameter.
        solver : str
        require : bool
            Raise when the re-check fails (default). ``False`` returns the margins anyway: for
            questions such as "how far are these printed numbers from satisfying the LMIs?".
        params, hint
            The setting and the advice an ``InfeasibleDesign`` should carry for the reader.
        **options
            The solver's settings, on top of the solver's defaults
            :data:`ccbook.lmi._solvers.SOLVER_DEFAULTS` (e.g. Clarabel ``max_threads=1``) and the
            program's ``options``; an option given here wins, e.g. ``max_threads=2``. A keyword of
            ``cvxpy.Problem.solve`` itself (``verbose``, ``warm_start``, ...) makes the solve go
            through ``Problem.solve`` (see the module notes).

        Returns
        -------
        Solution
            The values at the point, the objective, the status and the re-checked margins.

        Raises
        ------
        InfeasibleDesign
            On a SolverError, any status but ``optimal`` or ``optimal_inaccurate``, an inaccurate point
            that fails the re-check (or is not required to pass it), or (with ``require``) any point that
            fails the re-check. An inaccurate point whose every LMI passes the numpy re-check with its
            margin is a proof like any other; its ``status`` says it was inaccurate.
        """
        solver = check_solver(solver)
        for key, par in self.parameters.items():
            set_parameter(self.name, key, par, values[key], params)
        opts = solver_options(solver, {**self.options.get(solver, {}), **options})
        start = time.perf_counter()
        try:
            with warnings.catch_warnings():
                # an inaccurate solve is reported below as InfeasibleDesign, not as a warning
                warnings.filterwarnings("ignore", message="Solution may be inaccurate", category=UserWarning)
                status, point, objective = self._run(solver, opts)
        except ValueError as exc:
            # cvxpy's own data check ("Problem data contains NaN or Inf"): the setting is ill-scaled
            raise InvalidInput(
                self.name,
                dict(params or {}),
                f"the LMI data are not finite ({_first_line(exc)})",
                hint=SCALE_HINT,
            ) from None
        except cp.error.SolverError as exc:
            raise InfeasibleDesign(
                self.name,
                f"the solver {solver} stopped without a solution ({_first_line(exc)}); "
                "Clarabel reports most infeasible problems this way",
                params,
                hint=hint,
                status="solver_error",
            ) from None
        elapsed = time.perf_counter() - start
        if status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or point is None:
            raise InfeasibleDesign(
                self.name, f"solver {solver} returned status {status!r}", params, hint=hint, status=status
            )
        point.update({k: _as_numpy(p.value) for k, p in self.parameters.items()})
        margins = recheck(self.lmis, point, self.margin)
        failed = [m for m in margins.values() if not m.passed]
        if status == cp.OPTIMAL_INACCURATE and (failed or not require):
            # an inaccurate point is kept only as a proof: every LMI re-checked with its margin
            raise InfeasibleDesign(
                self.name, f"solver {solver} returned status {status!r}", params, hint=hint, status=status
            )
        if failed and require:
            worst = max(failed, key=lambda m: m.max_eig - m.bound)
            raise InfeasibleDesign(
                self.name,
                f"solver {solver} returned a point that fails the numpy re-check: LMI "
                f"{worst.name!r} has largest eigenvalue {worst.max_eig:.3g} (needs ≤ {worst.bound:.3g})",
                params,
                hint=hint or "try solver='CLARABEL' or a larger margin",
                status="recheck_failed",
            )
        return Solution(point, objective, status, solver, elapsed, margins)

    def _run(self, solver: str, opts: Mapping[str, Any]) -> tuple[str, dict | None, Any]:
        """One solve at the Parameters' values: ``(status, variable values, objective or its deferral)``.

        A re-solve with Clarabel takes the compiled path (:mod:`ccbook.lmi._compiled`), the first solve
        and any other solver ``Problem.solve``: both give the same numbers.
        """
        path = self._path(solver, opts)
        if path is not None:
            status, point = path.solve(opts)
            if point is None:
                return status, None, None
            return status, point, lambda: self._objective_at(point)  # the objective has no Parameter
        with self._lock:
            try:
                self.problem.solve(solver=solver, **opts)
            finally:
                if solver == cp.CLARABEL:
                    self._clarabel_solves += 1  # cvxpy now holds the compiled program
            status = self.problem.status
            if status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
                return status, None, None
            point = {k: _as_numpy(v.value) for k, v in self.variables.items()}
            return status, point, float(self.problem.value)

    def _path(self, solver: str, opts: Mapping[str, Any]) -> ClarabelPath | None:
        """The compiled Clarabel path, made at the second Clarabel solve (a program solved once has none)."""
        if solver != cp.CLARABEL or not PROBLEM_KEYWORDS.isdisjoint(opts) or not self._clarabel_solves:
            return None
        if self._compiled is None:
            self._compiled = ClarabelPath.compile(self.problem, self.variables, opts) or False
        return self._compiled or None

    def _objective_at(self, point: Mapping[str, np.ndarray]) -> float:
        """Cvxpy's value of the objective with the variables at ``point`` (what ``Problem.solve`` reports)."""
        with self._lock:
            for name, var in self.variables.items():
                var.save_value(point[name])
            return float(self.problem.objective.value)


def _as_numpy(value: Any) -> np.ndarray:
    if value is None:
        raise CcbookError("a variable has no value after an optimal solve")
    if hasattr(value, "toarray"):
        value = value.toarray()
    return np.array(value, dtype=float)


def _first_line(exc: Exception) -> str:
    text = str(exc).strip().splitlines()
    return text[0].split(". ")[0].rstrip(".") if text else type(exc).__name__
