"""LMI machinery: symmetric assembly, margins, status mapping and the numpy re-check."""

import cvxpy as cp
import numpy as np
import pytest

from ccbook.errors import CcbookError, InfeasibleDesign
from ccbook.lmi._program import Lmi, LmiProgram, block, diag, he, logdet, recheck
from ccbook.lmi._record import Check, Design, Margin


def _random_values(variables, rng):
    out = {}
    for name, var in variables.items():
        val = rng.normal(size=var.shape)
        if var.attributes["symmetric"]:
            val = val + val.T
        out[name] = val
    return out


def test_block_fills_the_lower_triangle_and_is_symmetric(rng):
    A = rng.normal(size=(3, 3))
    B = rng.normal(size=(3, 1))
    W = cp.Variable((3, 3), symmetric=True)
    Y = cp.Variable((1, 3))
    s = cp.Variable(1)

    def build(v):
        return block(
            [
                [he(A @ v["W"] + B @ v["Y"]), B @ diag(v["s"]) - v["Y"].T, np.zeros((3, 2))],
                [None, -2 * diag(v["s"]), np.ones((1, 2))],
                [None, None, 3.0 * np.eye(2)],
            ]
        )

    expr = build({"W": W, "Y": Y, "s": s})
    assert isinstance(expr, cp.Expression) and expr.shape == (6, 6)
    for _ in range(5):
        vals = _random_values({"W": W, "Y": Y, "s": s}, rng)
        M = build(vals)
        np.testing.assert_array_equal(M, M.T)
        W.value, Y.value, s.value = vals["W"], vals["Y"], vals["s"]
        np.testing.assert_allclose(expr.value, M, atol=1e-12)  # the same matrix as cvxpy sees


def test_block_rejects_missing_upper_blocks():
    with pytest.raises(CcbookError, match="None"):
        block([[None, np.eye(2)], [None, np.eye(2)]])


def test_recheck_reports_eigenvalues_and_verdicts():
    lmis = [
        Lmi("strict", lambda v: v["M"]),
        Lmi("weak", lambda v: v["N"], strict=False),
        Lmi("pos", lambda v: v["M"], strict=False, positive=True),
        Lmi("scalar", lambda v: v["c"] - 1.0, strict=False, elementwise=True),
    ]
    vals = {"M": np.diag([-1.0, -2e-7]), "N": np.diag([0.0, -1.0]), "c": np.array(1.5)}
    out = recheck(lmis, vals, margin=1e-6)
    assert out["strict"].max_eig == pytest.approx(-2e-7)
    assert not out["strict"].passed  # inside, but by less than half the margin
    assert out["weak"].passed and out["weak"].max_eig == 0.0
    assert not out["pos"].passed and out["pos"].max_eig == pytest.approx(1.0)
    assert not out["scalar"].passed and out["scalar"].max_eig == pytest.approx(0.5)


def test_recheck_refuses_a_non_symmetric_assembly():
    with pytest.raises(CcbookError, match="not symmetric"):
        recheck([Lmi("bad", lambda v: np.array([[-1.0, 1.0], [0.0, -1.0]]))], {})


def _lyapunov_program(margin=1e-6):
    A = np.array([[-1.0, 2.0], [0.0, -1.0]])
    X = cp.Variable((2, 2), symmetric=True)
    a = cp.Parameter(nonneg=True)
    lmis = [
        Lmi("decay", lambda v: he(v["X"] @ (A + v["a"] * np.eye(2)))),
        Lmi("X>0", lambda v: v["X"] - np.eye(2), strict=False, positive=True),
    ]
    return LmiProgram(
        "lyap", {"X": X}, {"a": a}, lmis=lmis, objective=lambda v: -cp.trace(v["X"]), margin=margin
    )


def test_program_solves_and_resolves_with_parameters():
    prog = _lyapunov_program()
    sol = prog.solve({"a": 0.2})
    assert sol.status == "optimal" and all(m.passed for m in sol.margins.values())
    X = sol.values["X"]
    assert np.max(np.linalg.eigvalsh(he(X @ (np.array([[-1.0, 2.0], [0, -1.0]]) + 0.2 * np.eye(2))))) <= -5e-7
    sol2 = prog.solve({"a": 0.5})
    assert sol2.objective < sol.objective  # a faster decay needs a larger X


def test_program_maps_infeasibility_to_infeasible_design():
    prog = _lyapunov_program()
    with pytest.raises(InfeasibleDesign) as info:
        prog.solve({"a": 1.5})  # A + 1.5 I is unstable: no Lyapunov matrix
    assert info.value.status in ("infeasible", "solver_error", "infeasible_inaccurate")
    assert "lyap" in str(info.value)


def test_program_maps_solver_error(monkeypatch):
    prog = _lyapunov_program()

    def boom(*args, **kwargs):
        raise cp.error.SolverError("Solver 'CLARABEL' failed. Try another solver.")

    monkeypatch.setattr(prog.problem, "solve", boom)
    with pytest.raises(InfeasibleDesign, match="stopped without a solution") as info:
        prog.solve({"a": 0.2})
    assert info.value.status == "solver_error"


def test_program_rejects_a_point_that_fails_the_recheck(monkeypatch):
    prog = _lyapunov_program()
    real_solve = prog.problem.solve

    def sloppy(*args, **kwargs):
        real_solve(*args, **kwargs)
        prog.variables["X"].value = prog.variables["X"].value * 0.0  # an "optimal" but wrong point

    monkeypatch.setattr(prog.problem, "solve", sloppy)
    with pytest.raises(InfeasibleDesign, match="fails the numpy re-check") as info:
        prog.solve({"a": 0.2})
    assert info.value.status == "recheck_failed"


@pytest.mark.parametrize("scale, accepted", [(1.0, True), (0.0, False)])
def test_an_inaccurate_point_is_kept_only_when_it_passes_the_recheck(monkeypatch, scale, accepted):
    """``optimal_inaccurate`` is no verdict either way: the numpy re-check of the point decides."""
    prog = _lyapunov_program()
    real_run = prog._run

    def inaccurate(solver, opts):
        status, point, objective = real_run(solver, opts)
        return cp.OPTIMAL_INACCURATE, {"X": point["X"] * scale}, objective

    monkeypatch.setattr(prog, "_run", inaccurate)
    if accepted:
        sol = prog.solve({"a": 0.2})
        assert sol.status == cp.OPTIMAL_INACCURATE and all(m.passed for m in sol.margins.values())
    else:
        with pytest.raises(InfeasibleDesign, match="optimal_inaccurate") as info:
            prog.solve({"a": 0.2})
        assert info.value.status == cp.OPTIMAL_INACCURATE
    with pytest.raises(InfeasibleDesign, match="optimal_inaccurate"):
        prog.solve({"a": 0.2}, require=False)  # not re-checked as a proof: refused


def test_scs_results_are_only_accepted_when_the_recheck_passes():
    prog = _lyapunov_program()
    try:
        sol = prog.solve({"a": 0.2}, solver="SCS", eps_abs=1e-3, eps_rel=1e-3)
    except InfeasibleDesign as exc:
        assert exc.status in ("recheck_failed", "optimal_inaccurate", "solver_error")
    else:
        assert all(m.passed for m in sol.margins.values())


def test_non_dpp_program_is_refused():
    X = cp.Variable((2, 2), symmetric=True)
    a = cp.Parameter()
    with pytest.raises(CcbookError, match="DPP"):
        LmiProgram("bad", {"X": X}, {"a": a}, lmis=[Lmi("q", lambda v: v["a"] * v["a"] * v["X"])])


def test_design_record_is_frozen_and_serialisable():
    d = Design("demo", "valid", {"R": np.eye(2)}, {"gamma": 2}, checks={"x0": Check("x0", False, 1.5)})
    assert not d.certified and d.failures() == ["x0"]
    with pytest.raises(ValueError):
        d.matrices["R"][0, 0] = 2.0
    with pytest.raises(TypeError):
        d.matrices["K"] = np.eye(2)
    out = d.to_dict()
    assert out["feasible"] is False and out["checks"]["x0"] is False and out["checks"]["values"]["x0"] == 1.5


def test_margin_maximisation_certifies_feasibility_and_rejects_infeasibility():
    A = np.array([[-1.0, 2.0], [0.0, -1.0]])
    X = cp.Variable((2, 2), symmetric=True)
    a = cp.Parameter(nonneg=True)
    lmis = [
        Lmi("decay", lambda v: he(v["X"] @ (A + v["a"] * np.eye(2)))),
        Lmi("X>I", lambda v: v["X"] - np.eye(2), strict=False, positive=True),
        Lmi("X<10I", lambda v: v["X"] - 10 * np.eye(2), strict=False),
    ]
    prog = LmiProgram("feasibility", {"X": X}, {"a": a}, lmis=lmis, maximize_margin=True)
    sol = prog.solve({"a": 0.2})
    assert sol.values["t"] > 1e-3 and sol.margins["decay"].max_eig <= -sol.values["t"] * 0.99
    with pytest.raises(InfeasibleDesign):
        prog.solve({"a": 1.2})


def test_logdet_dispatch():
    assert logdet(np.diag([2.0, 3.0])) == pytest.approx(np.log(6.0))
    assert logdet(-np.eye(2)) == -np.inf
    assert isinstance(logdet(cp.Variable((2, 2), symmetric=True)), cp.Expression)


def test_feasible_means_lmis_rechecked_and_certified_means_every_hypothesis():
    ok = Margin("decrease", -1e-3, -5e-7, True, True)
    bad = Margin("decrease", 2e-3, -5e-7, False, True)
    x0 = Check("x0_in_safe_set", False, 1.2, "x0ᵀRx0 ≤ 1")
    d = Design("demo", "valid", {"R": np.eye(2)}, margins={"decrease": ok}, checks={"x0_in_safe_set": x0})
    assert d.feasible and not d.certified
    rows = d.hypotheses()
    assert [r["name"] for r in rows] == ["LMI decrease", "x0_in_safe_set"]
    assert rows[1] == {"name": "x0_in_safe_set", "passed": False, "value": 1.2, "meaning": "x0ᵀRx0 ≤ 1"}
    out = d.to_dict()
    assert out["feasible"] is True and out["certified"] is False
    d2 = Design("demo", "valid", {"R": np.eye(2)}, margins={"decrease": bad})
    assert not d2.feasible and not d2.certified


def test_solver_defaults_are_passed_and_the_caller_overrides_them(monkeypatch):
    import clarabel
    from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL

    from ccbook.lmi._compiled import ClarabelPath
    from ccbook.lmi._solvers import SOLVER_DEFAULTS, solver_options

    program = _lyapunov_program()
    seen = []
    real = CLARABEL.parse_solver_opts

    def spy(verbose, opts, settings=None):  # Clarabel's settings of every solve, on both paths
        out = real(verbose, opts, settings)
        seen.append({"max_threads": out.max_threads, "max_iter": out.max_iter})
        return out

    monkeypatch.setattr(CLARABEL, "parse_solver_opts", staticmethod(spy))
    default_iter = clarabel.DefaultSettings().max_iter

    def settings(**options):  # the settings Clarabel solved with (the last made in the solve)
        seen.clear()
        solution = program.solve({"a": 0.2}, **options)
        return seen[-1], solution

    first, one = settings()  # through cvxpy.Problem.solve
    second, two = settings(max_threads=2, max_iter=80)  # the compiled path
    assert isinstance(program._compiled, ClarabelPath)
    assert first == {"max_threads": SOLVER_DEFAULTS["CLARABEL"]["max_threads"], "max_iter": default_iter}
    assert first["max_threads"] == 1
    assert second == {"max_threads": 2, "max_iter": 80}
    np.testing.assert_allclose(one.values["X"], two.values["X"], atol=1e-7)
    assert solver_options("SCS", {"eps": 1e-6}) == {"eps": 1e-6}  # no defaults for other solvers
    program.options = {"CLARABEL": {"max_iter": 77, "max_threads": 2}}  # the program's own options
    assert settings()[0] == {"max_threads": 2, "max_iter": 77}
    assert settings(max_iter=90)[0] == {"max_threads": 2, "max_iter": 90}
    with pytest.raises(TypeError):
        SOLVER_DEFAULTS["CLARABEL"]["max_threads"] = 4  # read-only: no global to mutate
