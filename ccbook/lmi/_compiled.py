"""The re-solve of a compiled LMI program with Clarabel, on cvxpy's own data without its per-solve work.

For a DPP problem, ``cvxpy.Problem.solve`` skips the reductions after the first solve, but each solve
still multiplies the parameter tensor by the parameter vector and slices the product into sparse
matrices, builds Clarabel's (empty) quadratic term and its cones, recovers every dual variable through
every reduction (the PSD duals from their triangles), and evaluates the objective at the point. For
ccbook's small LMIs that work costs one to six times Clarabel's own solve time
(``python -m ccbook bench``, ``resolve_over_solver``). :class:`ClarabelPath` keeps what cvxpy
computed once and redoes only what the parameter values change:

1. the parameter vector (cvxpy's ``get_parameter_vector``, after each reduction's
   ``update_parameters``) and the product ``reduced_A @ vector`` (cvxpy's own sparse product);
2. A and b read off that product by the index structure cvxpy's slicing gives (fixed for the
   compiled problem); the objective's c is not parametrised in ccbook's programs and is kept;
3. cvxpy's data check (NaN, Inf), then ``clarabel.DefaultSolver(P, q, A, b, cones, settings)`` with
   the settings cvxpy's Clarabel interface makes from the same options (cvxpy's own update path when
   a kept solver allows a data update);
4. the status by cvxpy's Clarabel inversion; the values of the variables read off Clarabel's x by
   the index map that cvxpy's inversion applies (found once by inverting probe vectors).

Notes
-----
Every number Clarabel receives and every value returned is the one ``Problem.solve`` gives, bit for
bit: the same operations on the same numbers (the index maps are checked on three probe vectors, the
data on the first solve's, and the values keep the memory layout cvxpy returns them in, on which
later matrix products may depend). A problem whose compiled form is not of this kind (a quadratic or
parametrised objective, parametrised bounds, kept zeros, a reduction that is not an index map)
gets no path: :meth:`ClarabelPath.compile` returns None and the caller uses ``Problem.solve``.
A solve that does not end optimal is unpacked by cvxpy itself, so its errors and statuses are cvxpy's.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import cvxpy as cp
import numpy as np
import scipy.sparse as sp
from cvxpy.problems.problem import SolverStats

from ccbook.lmi import _clock as clock

__all__ = ["ClarabelPath", "PROBLEM_KEYWORDS"]

#: keywords of ``Problem.solve`` (or of cvxpy's unpacking) rather than Clarabel settings: a solve given
#: any of them goes through ``cvxpy.Problem.solve``
PROBLEM_KEYWORDS = frozenset(
    {
        "verbose",
        "warm_start",
        "solver_verbose",
        "gp",
        "qcp",
        "requires_grad",
        "enforce_dpp",
        "ignore_dpp",
        "canon_backend",
        "method",
        "solver_path",
        "bibtex",
        "nlp",
        "use_quad_obj",
        "accept_unknown",
    }
)


class _Unsuitable(Exception):
    """The compiled problem is not of the kind :class:`ClarabelPath` handles."""


class _Primal:
    """Clarabel's result without its dual point (cvxpy's inversion then recovers no dual variable)."""

    z = None

    def __init__(self, x, status, obj_val=0.0, solve_time=0.0, iterations=0):
        self.x, self.status, self.obj_val = x, status, obj_val
        self.solve_time, self.iterations = solve_time, iterations

    @classmethod
    def of(cls, result) -> _Primal:
        return cls(result.x, result.status, result.obj_val, result.solve_time, result.iterations)


class _VariableMap:
    """Where one variable's entries sit in Clarabel's x, and the layout cvxpy returns them in."""

    def __init__(self, index: np.ndarray, fortran: bool, plus_zero: np.ndarray):
        self.index, self.shape, self.fortran = index.ravel(), index.shape, fortran
        self.plus_zero = None if not plus_zero.any() else (True if plus_zero.all() else plus_zero)

    def read(self, x: np.ndarray) -> np.ndarray:
        out = x[self.index].reshape(self.shape)
        if self.fortran:
            out = np.asfortranarray(out)
        if self.plus_zero is True:
            out += 0.0  # cvxpy's recovery adds zeros here (symmetric matrices): −0.0 becomes 0.0
        elif self.plus_zero is not None:
            out[self.plus_zero] += 0.0
        return out


class ClarabelPath:
    """Re-solves of one compiled cvxpy problem with Clarabel (see the module notes).

    Build it with :meth:`compile` after the problem has been solved once with Clarabel through
    ``Problem.solve`` (cvxpy then holds the compiled, parametrised program).

    Parameters
    ----------
    problem : cvxpy.Problem
    variables : mapping of str → cvxpy.Variable
        The variables whose values a solve returns.
    options : mapping
        Clarabel settings of the compiling call (they do not change the compiled data).
    """

    def __init__(self, problem: cp.Problem, variables: Mapping[str, cp.Variable], options: Mapping[str, Any]):
        from cvxpy.cvxcore.python import canonInterface
        from cvxpy.lin_ops import lin_op
        from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL, dims_to_solver_cones
        from cvxpy.reductions.solvers.solving_chain import _validate_problem_data

        data, chain, inverse = problem.get_problem_data(cp.CLARABEL, solver_opts=dict(options))
        prog = data.get(cp.settings.PARAM_PROB)
        _require_plain(problem, chain, prog, CLARABEL)
        self.problem, self.chain, self.inverse, self.prog = problem, chain, inverse, prog
        self._vector_of = canonInterface.get_parameter_vector
        self._validate = _validate_problem_data
        self._solver_name = chain.solver.name()
        stored = np.diff(sp.csc_array(prog.q).indptr)  # entries per column of the objective's tensor
        stored[prog.param_id_to_col[lin_op.CONSTANT_ID]] = 0
        if stored.any():
            raise _Unsuitable("the objective depends on a parameter")
        self.c, self.dims = data[cp.settings.C], data["dims"]
        self._layout(data, prog.reduced_A)
        n = self.c.size
        self.P = sp.triu(sp.csc_array((n, n))).tocsc()
        self.cones = dims_to_solver_cones(self.dims)
        self.maps = _variable_maps(chain, inverse, variables, n)

    @classmethod
    def compile(
        cls, problem: cp.Problem, variables: Mapping[str, cp.Variable], options: Mapping[str, Any]
    ) -> ClarabelPath | None:
        """The path for ``problem``, or None when its compiled form is not of the kind handled here."""
        try:
            return cls(problem, variables, options)
        except (_Unsuitable, AttributeError, KeyError, TypeError, ValueError):
            return None

    def _layout(self, data, reduced) -> None:
        """The index structure of A and b in the product ``reduced_A @ vector``, checked on ``data``."""
        if (
            reduced.reduced_mat is None
            or reduced.problem_data_index is None
            or reduced.mapping_nonzero is not None
        ):
            raise _Unsuitable("no reduced parameter tensor")
        indices, indptr, shape = reduced.problem_data_index
        A = data[cp.settings.A]
        self.na = int(indptr[-2])
        self.rows_b = np.asarray(indices[self.na :])
        if np.unique(self.rows_b).size != self.rows_b.size or shape[1] != A.shape[1] + 1:
            raise _Unsuitable("b has repeated rows")
        self._A = sp.csc_array((-A.data, A.indices, A.indptr), shape=A.shape)
        A_check, b_check = self._matrices(self._vector())
        same = (
            np.array_equal(A.indices, indices[: self.na])
            and np.array_equal(A.indptr, indptr[:-1])
            and A_check.indices.dtype == A.indices.dtype
            and A_check.indptr.dtype == A.indptr.dtype
            and A_check.data.dtype == A.data.dtype
            and A_check.data.tobytes() == A.data.tobytes()
            and b_check.tobytes() == np.asarray(data[cp.settings.B], dtype=float).tobytes()
        )
        if not same:
            raise _Unsuitable("A, b differ from cvxpy's")

    def _vector(self) -> np.ndarray:
        prog = self.prog
        return self._vector_of(
            prog.total_param_size,
            prog.param_id_to_col,
            prog.param_id_to_size,
            lambda i: np.array(prog.id_to_param[i].value),
        )

    def _matrices(self, vector: np.ndarray) -> tuple[Any, np.ndarray]:
        """A and b at a parameter vector.

        A is one sparse matrix whose values each solve replaces: Clarabel copies what it is given, and
        building a new matrix would check the fixed indices again.
        """
        flat = self.prog.reduced_A.reduced_mat @ vector
        A = self._A
        A.data = -flat[: self.na]
        b = np.zeros(A.shape[0])
        b[self.rows_b] += flat[self.na :]
        return A, b

    def solve(self, options: Mapping[str, Any]) -> tuple[str, dict[str, np.ndarray] | None]:
        """Solve at the Parameters' current values: ``(status, values of the variables or None)``.

        Raises what ``Problem.solve`` raises: ``ValueError`` for data that are not finite,
        ``cvxpy.error.SolverError`` when Clarabel stops without a solution. Clarabel's own time goes to
        :func:`ccbook.lmi._clock.record` and to ``problem.solver_stats``, as after ``Problem.solve``.
        """
        problem = self.problem
        for reduction in self.chain.reductions:
            reduction.update_parameters(problem)
        A, b = self._matrices(self._vector())
        data = {
            cp.settings.A: A,
            cp.settings.B: b,
            cp.settings.C: self.c,
            cp.settings.LOWER_BOUNDS: self.prog.lower_bounds,
            cp.settings.UPPER_BOUNDS: self.prog.upper_bounds,
            "dims": self.dims,
        }
        self._validate(data)
        result = self._clarabel(data, A, b, options)
        clock.record(result.solve_time)
        solution = self.chain.solver.invert(_Primal.of(result), self.inverse[-1])
        problem._solver_stats = SolverStats.from_dict(solution.attr, self._solver_name)
        if solution.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            problem.unpack_results(result, self.chain, self.inverse)  # cvxpy's statuses and errors
            return problem.status, None
        x = np.asarray(result.x, dtype=float)  # an inaccurate point too: the caller re-checks it
        return solution.status, {name: m.read(x) for name, m in self.maps.items()}

    def _clarabel(self, data, A, b, options):
        import clarabel

        cache = self.problem._solver_cache
        kept = cache.get(self._solver_name)
        if kept is not None and hasattr(kept, "update") and kept.is_data_update_allowed():
            return self.chain.solve_via_data(self.problem, data, True, False, dict(options))
        solver = clarabel.DefaultSolver(
            self.P, self.c, A, b, self.cones, self.chain.solver.parse_solver_opts(False, dict(options))
        )
        result = solver.solve()
        cache[self._solver_name] = solver
        return result


def _require_plain(problem, chain, prog, clarabel_class) -> None:
    """The compiled program is cvxpy's cached conic program for Clarabel, linear objective, fixed bounds."""
    if type(chain.solver) is not clarabel_class or prog is None or problem._cache.param_prog is not prog:
        raise _Unsuitable("not cvxpy's cached Clarabel program")
    if prog.P is not None or prog.lb_tensor is not None or prog.ub_tensor is not None:
        raise _Unsuitable("a quadratic objective or parametrised bounds")
    if not prog.formatted or prog.total_param_size == 0:
        raise _Unsuitable("no parameters")


def _variable_maps(chain, inverse, variables, n: int) -> dict[str, _VariableMap]:
    """Each variable's index map from Clarabel's x, found by cvxpy's inversion of probe vectors.

    Probes: 1…n (the indices), random normal numbers (the map copies them exactly) and −0.0 (where the
    recovery adds a zero, turning −0.0 into 0.0).
    """
    ramp = np.arange(1.0, n + 1.0)
    noise = np.random.default_rng(0).standard_normal(n)
    zeros = np.full(n, -0.0)
    probes = [_invert(chain, inverse, x) for x in (ramp, noise, zeros)]
    out = {}
    for name, var in variables.items():
        at_ramp, at_noise, at_zero = (np.array(p[var.id], dtype=float) for p in probes)
        index = at_ramp - 1.0
        if not (np.all(index == np.round(index)) and np.all((index >= 0) & (index < n))):
            raise _Unsuitable(f"variable {name} is not an index map of x")
        index = index.astype(np.intp)
        fortran = bool(at_ramp.flags.f_contiguous and not at_ramp.flags.c_contiguous)
        vmap = _VariableMap(index, fortran, ~np.signbit(at_zero))
        if not (
            _same(vmap.read(noise), at_noise)
            and _same(vmap.read(zeros), at_zero)
            and _same(vmap.read(ramp), at_ramp)
        ):
            raise _Unsuitable(f"variable {name} is not recovered by its index map")
        out[name] = vmap
    return out


def _invert(chain, inverse, x: np.ndarray) -> dict:
    return chain.invert(_Primal(list(x), "Solved"), inverse).primal_vars


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit, in the same shape and memory layout."""
    return (
        a.shape == b.shape
        and a.flags.c_contiguous == b.flags.c_contiguous
        and a.flags.f_contiguous == b.flags.f_contiguous
        and a.tobytes() == b.tobytes()
    )
