"""The compiled Clarabel path of re-solves (ccbook.lmi._compiled): cvxpy's numbers, errors and options."""

import cvxpy as cp
import numpy as np
import pytest

from ccbook.errors import CcbookError, InfeasibleDesign, InvalidInput
from ccbook.lmi._blocks import _assemble
from ccbook.lmi._clock import solver_clock
from ccbook.lmi._compiled import ClarabelPath
from ccbook.lmi._conditions import contains_point, inside_polytope, sector_region
from ccbook.lmi._program import Lmi, LmiProgram, block, diag, he, recheck
from ccbook.lmi._record import Margin

A = np.array([[0.0, 1.0], [1.0, 0.0]])
B = np.array([[0.0, 0.5], [1.0, 0.0]])  # two inputs: Y, Z of shape (2, 2) are stored column-major by cvxpy


def _saturation_program(**kw):
    """Section 2.3's design with two inputs: log det, symmetric W, (p, n) matrices, vector s."""
    n, p = 2, 2
    var = {
        "W": cp.Variable((n, n), symmetric=True),
        "Y": cp.Variable((p, n)),
        "Z": cp.Variable((p, n)),
        "s": cp.Variable(p),
    }
    par = {"u2": cp.Parameter(p, nonneg=True), "x0": cp.Parameter((n, 1))}

    def decrease(v):
        return block(
            [[he(A @ v["W"] + B @ v["Y"]), B @ diag(v["s"]) - (v["Y"] - v["Z"]).T], [None, -2 * diag(v["s"])]]
        )

    lmis = [Lmi("decrease", decrease), *sector_region(p, X="W"), contains_point("x0", X="W")]
    lmis += inside_polytope(np.vstack([np.eye(n), -np.eye(n)]) / 2.0, X="W")
    return LmiProgram("sat", var, par, lmis=lmis, objective=lambda v: cp.log_det(v["W"]), **kw)


def _margin_program():
    """A feasibility question (maximise t): scalar variable t, one strict and one non-strict LMI."""
    X = cp.Variable((2, 2), symmetric=True)
    a = cp.Parameter(nonneg=True)
    lmis = [
        Lmi("decay", lambda v: he(v["X"] @ (A - 2.0 * np.eye(2) + v["a"] * np.eye(2)))),
        Lmi("X>I", lambda v: v["X"] - np.eye(2), strict=False, positive=True),
        Lmi("X<10I", lambda v: v["X"] - 10 * np.eye(2), strict=False),
    ]
    return LmiProgram("margin", {"X": X}, {"a": a}, lmis=lmis, maximize_margin=True)


_SETTINGS = {
    "sat": [
        {"u2": np.array([1.0, 1.0]), "x0": np.array([[0.5], [0.0]])},
        {"u2": np.array([1.44, 0.8]), "x0": np.array([[0.3], [-0.2]])},
        {"u2": np.array([2.0, 0.5]), "x0": np.array([[-0.4], [0.1]])},
    ],
    "margin": [{"a": 0.2}, {"a": 0.5}, {"a": 0.8}],
}


def _plain(program, values):
    """What cvxpy itself returns: set the Parameters, ``Problem.solve``, read every variable."""
    for key, par in program.parameters.items():
        par.value = values[key]
    program.problem.solve(solver="CLARABEL", max_threads=1)
    out = {k: np.array(v.value, dtype=float) for k, v in program.variables.items()}
    return program.problem.status, out, float(program.problem.value)


def _same(a, b):
    return (
        a.shape == b.shape
        and a.flags.c_contiguous == b.flags.c_contiguous
        and a.flags.f_contiguous == b.flags.f_contiguous
        and a.tobytes() == b.tobytes()
    )


@pytest.mark.parametrize("make", [_saturation_program, _margin_program])
def test_resolves_return_cvxpys_numbers_bit_for_bit(make):
    fast, reference = make(), make()
    settings = _SETTINGS[fast.name]
    for values in settings + settings[::-1]:
        sol = fast.solve(values)
        status, plain, objective = _plain(reference, values)
        assert status == sol.status == "optimal"
        for key, value in plain.items():
            assert _same(sol.values[key], value), key  # values and their memory layout
        assert sol.objective == objective
        assert sol.margins == recheck(reference.lmis, {**plain, **values}, reference.margin)
    assert isinstance(fast._compiled, ClarabelPath)  # the re-solves took the compiled path


def test_a_deferred_objective_is_the_one_of_its_own_solve():
    program = _saturation_program()
    program.solve(_SETTINGS["sat"][0])
    first = program.solve(_SETTINGS["sat"][1])
    second = program.solve(_SETTINGS["sat"][2])
    assert callable(first._objective)  # not evaluated yet
    expected = [_plain(_saturation_program(), _SETTINGS["sat"][i])[2] for i in (1, 2)]
    assert [second.objective, first.objective] == expected[::-1]


def test_errors_are_those_of_cvxpy_solve():
    fast, reference = _margin_program(), _margin_program()
    fast.solve({"a": 0.2}), reference.solve({"a": 0.2})
    with pytest.raises(InfeasibleDesign) as got:
        fast.solve({"a": 3.0})  # A + I is unstable: no X
    with pytest.raises(InfeasibleDesign) as want:
        reference.solve({"a": 3.0}, warm_start=True)  # a Problem.solve keyword: cvxpy's own path
    assert isinstance(fast._compiled, ClarabelPath) and reference._compiled is None
    assert str(got.value) == str(want.value) and got.value.status == want.value.status
    with pytest.raises(InfeasibleDesign, match="returned status 'user_limit'"):
        fast.solve({"a": 0.2}, max_iter=1)


def test_a_failed_clarabel_solve_is_a_solver_error_on_both_paths(monkeypatch):
    import clarabel

    real, failing = clarabel.DefaultSolver, []

    class Failed:  # Clarabel's result, but "NumericalError"
        def __init__(self, result):
            self.x, self.z, self.s, self.obj_val = result.x, result.z, result.s, result.obj_val
            self.solve_time, self.iterations, self.status = (
                result.solve_time,
                result.iterations,
                "NumericalError",
            )

    class Solver:  # fails once ``failing`` holds something (also after a data update)
        def __init__(self, *args):
            self.solver = real(*args)

        def solve(self):
            result = self.solver.solve()
            return Failed(result) if failing else result

        def __getattr__(self, name):
            return getattr(self.solver, name)

    monkeypatch.setattr(clarabel, "DefaultSolver", Solver)
    program = _margin_program()
    program.solve({"a": 0.2})
    failing.append(True)
    messages = []
    for keyword in ({}, {"warm_start": True}):  # the compiled path, then cvxpy's
        with pytest.raises(InfeasibleDesign, match="stopped without a solution") as info:
            program.solve({"a": 0.2}, **keyword)
        assert info.value.status == "solver_error"
        messages.append(str(info.value))
    assert messages[0] == messages[1]
    assert isinstance(program._compiled, ClarabelPath)


def test_data_that_overflow_are_bad_input_on_both_paths():
    X, a = cp.Variable((2, 2), symmetric=True), cp.Parameter()
    lmis = [
        Lmi("huge", lambda v: he(v["X"]) + 1e300 * v["a"] * v["X"]),
        Lmi("X<I", lambda v: v["X"] - np.eye(2)),
    ]
    program = LmiProgram("huge", {"X": X}, {"a": a}, lmis=lmis, maximize_margin=True)
    program.solve({"a": 0.0})
    for keyword in ({}, {"warm_start": True}):
        with pytest.raises(InvalidInput, match="not finite"):
            program.solve({"a": 1e10}, **keyword)  # 1e310 X: inf in A
    assert isinstance(program._compiled, ClarabelPath)


def test_a_parameter_cvxpy_refuses_is_still_refused():
    program = _saturation_program()
    program.solve(_SETTINGS["sat"][0])
    with pytest.raises(InvalidInput, match="nonnegative"):
        program.solve({"u2": np.array([-1.0, 1.0]), "x0": np.array([[0.5], [0.0]])})
    with pytest.raises(InvalidInput, match="dimensions"):
        program.solve({"u2": np.array([1.0, 1.0, 1.0]), "x0": np.array([[0.5], [0.0]])})
    listed = program.solve({"u2": [1.0, 1.0], "x0": np.array([[0.5], [0.0]])})  # a list: cvxpy converts it
    np.testing.assert_array_equal(listed.values["W"], program.solve(_SETTINGS["sat"][0]).values["W"])


def test_a_parametrised_objective_keeps_cvxpys_path():
    def weighted():
        X, a = cp.Variable((2, 2), symmetric=True), cp.Parameter(nonneg=True)
        lmis = [
            Lmi("decay", lambda v: he(v["X"] @ (A - 2.0 * np.eye(2))) + v["a"] * np.eye(2)),
            Lmi("X>I", lambda v: v["X"] - np.eye(2), strict=False, positive=True),
        ]
        return LmiProgram("w", {"X": X}, {"a": a}, lmis=lmis, objective=lambda v: -v["a"] * cp.trace(v["X"]))

    program, reference = weighted(), weighted()
    for a in (0.2, 0.3, 0.25):
        solution = program.solve({"a": a})
        status, plain, objective = _plain(reference, {"a": a})
        assert _same(solution.values["X"], plain["X"]) and solution.objective == objective
    assert program._compiled is False  # the objective's data depend on a: no compiled path


def test_scs_and_solve_keywords_go_through_cvxpy():
    program = _margin_program()
    first = program.solve({"a": 0.2}, solver="SCS", eps_abs=1e-9, eps_rel=1e-9, require=False)
    again = program.solve({"a": 0.2}, solver="SCS", eps_abs=1e-9, eps_rel=1e-9, require=False)
    assert program._compiled is None  # no Clarabel solve yet: nothing compiled
    np.testing.assert_allclose(first.values["X"], again.values["X"], atol=1e-6)
    clarabel = program.solve({"a": 0.2})
    np.testing.assert_allclose(clarabel.values["t"], first.values["t"], atol=1e-5)
    program.solve({"a": 0.2}, verbose=False)  # a Problem.solve keyword, not a Clarabel setting
    assert program._compiled is None
    program.solve({"a": 0.2})
    assert isinstance(program._compiled, ClarabelPath)


def test_the_clock_sees_every_solve_and_the_solver_stats_are_kept():
    program = _margin_program()
    with solver_clock() as times:
        program.solve({"a": 0.2})  # cvxpy
        program.solve({"a": 0.4})  # compiled
        assert times[-1] == program.problem.solver_stats.solve_time
    assert len(times) == 2 and all(t > 0 for t in times)
    program.solve({"a": 0.2})
    assert len(times) == 2  # the clock is closed
    assert cp.Problem.solve.__name__ == "solve"  # and cvxpy is as it was


def test_grouped_recheck_equals_one_eigvalsh_per_lmi(rng):
    def one_by_one(lmis, values, margin):  # the re-check as written before the grouping
        out = {}
        for lmi in lmis:
            G = np.atleast_2d(np.asarray(lmi.normalized(values), dtype=float))
            top = float(np.max(G)) if lmi.elementwise else float(np.linalg.eigvalsh(0.5 * (G + G.T))[-1])
            bound = -0.5 * margin if lmi.strict else 0.0
            out[lmi.name] = Margin(lmi.name, top, bound, top <= bound, lmi.strict)
        return out

    for _ in range(20):
        mats = {
            f"M{i}": rng.normal(size=(n, n)) * 10.0 ** rng.integers(-4, 4)
            for i, n in enumerate([3, 5, 3, 1, 5])
        }
        mats = {k: M + M.T for k, M in mats.items()}
        mats["c"] = rng.normal(size=3)
        lmis = [Lmi(k, lambda v, k=k: v[k], strict=bool(i % 2)) for i, k in enumerate(mats) if k != "c"]
        lmis.insert(2, Lmi("c", lambda v: v["c"], elementwise=True, positive=True))
        assert recheck(lmis, mats, 1e-6) == one_by_one(lmis, mats, 1e-6)
    skew = np.array([[-1.0, 1.0], [0.0, -1.0]])
    lmis = [
        Lmi("fine", lambda v: -np.eye(2)),
        Lmi("first", lambda v: skew),
        Lmi("late", lambda v: np.ones((2, 3))),
    ]
    with pytest.raises(CcbookError, match="'first' is not symmetric"):
        recheck(lmis, {})
    with pytest.raises(CcbookError, match="'late' is not symmetric"):
        recheck([Lmi("other", lambda v: -np.eye(1)), lmis[2]], {})


def test_assembly_equals_numpy_block(rng):
    a, b, c = rng.normal(size=(2, 2)), rng.normal(size=(2, 3)), rng.normal(size=(3, 3))
    grid = [[a, b], [b.T, c]]
    assert _assemble(grid).tobytes() == np.block(grid).tobytes()
    with pytest.raises(ValueError):
        _assemble([[a, b], [b, c]])  # a misfit is numpy's error


def test_parameter_values_are_stored_as_cvxpy_stores_them():
    from ccbook.lmi._solvers import set_parameter

    near = np.array([[1.0, 2.0], [2.0 + 1e-12, 1.0]])  # cvxpy accepts it, unprojected
    cases = [
        ({}, np.ones((2, 2))),
        ({"symmetric": True}, np.array([[1.0, -0.0], [0.0, 3.0]])),
        ({"symmetric": True}, near),
        ({"symmetric": True}, np.array([[1.0, 2.0], [0.0, 1.0]])),
        ({"nonneg": True}, np.array([[0.0, 2.0], [1.0, 3.0]])),
        ({"pos": True}, np.array([[1e-9, 2.0], [1.0, 3.0]])),
        ({"nonneg": True}, np.array([[-1e-3, 2.0], [1.0, 3.0]])),
        ({}, [[1.0, 2.0], [3.0, 4.0]]),
    ]
    for attributes, value in cases:
        mine, theirs = cp.Parameter((2, 2), **attributes), cp.Parameter((2, 2), **attributes)
        try:
            theirs.value = value
        except ValueError as exc:
            with pytest.raises(InvalidInput, match=str(exc).split(".")[0]):
                set_parameter("p", "k", mine, value)
            continue
        set_parameter("p", "k", mine, value)
        assert type(mine.value) is type(theirs.value) and _same(
            np.asarray(mine.value), np.asarray(theirs.value)
        )
    scalar, twin = cp.Parameter(pos=True), cp.Parameter(pos=True)
    set_parameter("p", "k", scalar, np.float64(2.5))
    twin.value = np.float64(2.5)
    assert type(scalar.value) is type(twin.value) and scalar.value == twin.value
