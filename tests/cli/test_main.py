"""The command line contract (README, "The command line"): output, JSON and exit codes."""

import json
import subprocess
import sys

import pytest

from ccbook.cli import main
from ccbook.errors import InvalidInput


def _run(*args):
    return subprocess.run(
        [sys.executable, "-m", "ccbook", *args], capture_output=True, text=True, timeout=300
    )


def test_design_json_reports_a_rechecked_feasible_design():
    proc = _run("design", "saturation-demo", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["case"] == "saturation-demo" and out["feasible"] is True
    for key in ("params", "form", "solver", "solve_ms", "matrices", "scalars", "checks"):
        assert key in out
    assert {"R", "K"} <= set(out["matrices"])
    assert out["checks"]["x0_in_safe_set"] and out["checks"]["safe_set_in_constraints"]
    assert all(v < 0 for v in out["checks"]["lmi_margins"].values())


@pytest.mark.parametrize(
    "args, code, words",
    [
        (("design", "no-such-case"), 2, "unknown case"),
        (("design", "saturation-demo", "--set", "nokey=1"), 2, "nokey"),
        (("design", "saturation-demo", "--set", "u_max=-2"), 2, "u_max"),
        (("design", "saturation-demo", "--set", "u_max"), 2, "KEY=VALUE"),
        (("design", "saturation-demo", "--form", "thesis"), 2, "form"),
        (("simulate", "saturation-demo", "--controller", "magic"), 2, "controller"),
        (("design", "saturation-demo", "--set", "u_max=0.3"), 3, "hint"),
        (("figures", "9", "--out", "unused"), 2, "chapter"),
        (("nonsense",), 2, "invalid choice"),
    ],
)
def test_errors_are_one_line_with_the_right_exit_code(args, code, words, capsys):
    assert main(list(args)) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and words in err


def test_infeasible_exit_from_a_real_process():
    proc = _run("design", "saturation-demo", "--set", "u_max=0.3")
    assert proc.returncode == 3
    assert proc.stderr.count("\n") == 1 and "saturation-demo" in proc.stderr and "u_max" in proc.stderr


def test_simulate_json_metrics(capsys):
    assert main(["simulate", "saturation-demo", "--json", "--set", "t_final=5"]) == 0
    out = json.loads(capsys.readouterr().out)
    m = out["metrics"]
    assert out["controller"] == "saturated" and out["t_final"] == pytest.approx(5.0)
    assert m["max_constraint"] <= 1.0 and m["max_abs_u"][0] <= m["u_max"][0]
    assert m["final_error_norm"] < 1e-2 and m["updates"] == 5000
    assert (
        main(
            [
                "simulate",
                "saturation-demo",
                "--json",
                "--controller",
                "sample-hold",
                "--set",
                "t_final=5",
                "--set",
                "h=0.2",
            ]
        )
        == 0
    )
    m = json.loads(capsys.readouterr().out)["metrics"]
    assert m["updates"] == 25 and m["min_inter_update"] == pytest.approx(0.2)


def test_cases_and_figures(tmp_path, capsys):
    assert main(["cases", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert listing["saturation-demo"]["params"]["u_max"]["default"] == 1.0
    assert main(["figures", "2", "--out", str(tmp_path)]) == 0
    written = sorted(p.name for p in tmp_path.glob("*.png"))
    assert "ch02_fig03_blf.png" in written and len(written) >= 3
    assert all((tmp_path / name).stat().st_size > 10_000 for name in written)


def test_bench_reports_every_figure(capsys):
    assert main(["bench", "saturation-demo", "--json", "--runs", "2", "--no-compile"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert "compile" not in report and "falsify" not in report  # no pendulum, no attack
    row = report["cases"]["saturation-demo"]
    for key in (
        "first_design_ms",
        "resolve_ms",
        "rebuild_ms",
        "simulate_ms",
        "cycle_ms",
        "rebuild_over_resolve",
    ):
        assert row[key] > 0
    assert report["engine"]["simulate_ms"] > 0


def _strict(text):
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def _error(capsys, argv, code):
    """Run ``argv`` (with --json) and return the JSON error object; checks the one-line stderr."""
    assert main([*argv, "--json"]) == code
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and "Traceback" not in err
    record = _strict(out)
    assert {"kind", "key", "value", "allowed", "hint", "message"} <= set(record)
    return record


@pytest.mark.parametrize(
    "argv, key",
    [
        (("design", "et-example", "--set", "tol=1e-300"), "tol"),
        (("design", "et-example", "--set", "tol=1e-15"), "(h_max - h_min)/tol"),
        (("simulate", "saturation-demo", "--set", "dt=1e-9"), "t_final/dt"),
        (("simulate", "saturation-demo", "--set", "t_final=1e9"), "t_final"),
        (("simulate", "saturation-demo", "--set", "t_final=2e5"), "t_final/dt"),
        (("simulate", "saturation-demo", "--controller", "sample-hold", "--set", "h=1e-9"), "t_final/h"),
        (("simulate", "ip-example", "--set", "dt=1e-9"), "t_final/dt"),
        (("bench", "saturation-demo", "--runs", "1000000000"), "runs"),
        (("bench", "saturation-demo", "--runs", "0"), "runs"),
        (("bench", "saturation-demo", "--runs", "-3"), "runs"),
    ],
)
def test_requests_above_a_limit_are_refused_before_work(argv, key, capsys):
    record = _error(capsys, list(argv), 2)
    assert record["kind"] == "bad_input" and record["key"] == key


_GRID = ("sweep", "pendulum", "--x", "u_max=4:6:2", "--y", "w_bar=1:2:2")


@pytest.mark.parametrize(
    "argv, key",
    [
        (("sweep", "pendulum", "--x", "u_max=1:2:10000000000", "--y", "w_bar=1:2:2"), "--x"),
        ((*_GRID, "--set", "u_max=abc"), "u_max"),
        ((*_GRID, "--workers", "1000"), "--workers"),
        ((*_GRID, "--workers", "0"), "--workers"),
        ((*_GRID, "--workers", "-1"), "--workers"),
        ((*_GRID, "--scheduler", ""), "--scheduler"),
        (("falsify", "pendulum", "--runs", "100000", "--set", "t_final=1000"), "runs"),
        (("bench", "saturation-demo", "--falsify-runs", "-1"), "--falsify-runs"),
    ],
)
def test_work_is_refused_before_it_starts(argv, key, capsys, monkeypatch, tmp_path):
    import ccbook.studies._bench as bench
    import ccbook.studies._sweeps as sweeps
    from ccbook.cases._base import Case

    def started(*args, **kwargs):
        pytest.fail(f"work started before {key} was checked")

    monkeypatch.setattr(Case, "design", started)
    monkeypatch.setattr(sweeps, "ProcessPoolExecutor", started)
    monkeypatch.setattr(bench, "bench_engine", started)
    out = () if argv[0] != "sweep" else ("--out", str(tmp_path / "map.csv"))
    assert main([*argv, *out]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"bad input: {key} = " in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_sweep_refuses_an_out_whose_picture_is_a_folder_before_solving(capsys, monkeypatch, tmp_path):
    import ccbook.studies._sweeps as sweeps

    monkeypatch.setattr(sweeps, "ProcessPoolExecutor", lambda *a, **k: pytest.fail("the sweep started"))
    (tmp_path / "map.png").mkdir()
    assert main([*_GRID, "--out", str(tmp_path / "map.csv")]) == 2
    err = capsys.readouterr().err
    assert "bad input: --out = " in err and "map.png is a folder" in err
    assert not (tmp_path / "map.csv").exists()


@pytest.mark.parametrize(
    "argv, key",
    [
        (("design", "ip-example", "--set", "N=" + "9" * 5000), "N"),  # refused before int() parses it
        (("design", "et-example", "--set", "h_min=1e3", "--set", "h_max=2e3"), "h_min"),  # e^(μ h) overflows
        (("design", "pendulum", "--form", "valid", "--set", "form=thesis"), "--form"),
    ],
)
def test_inputs_that_raised_tracebacks_are_bad_input(argv, key, capsys):
    record = _error(capsys, list(argv), 2)
    assert record["kind"] == "bad_input" and record["key"] == key


def test_a_lemma8_without_a_solution_is_a_design_not_a_crash(capsys):
    code = main(["design", "umr-et", "--set", "gamma2=1e6", "--json"])
    record = _strict(capsys.readouterr().out)
    assert code in (0, 3, 4) and record["case"] == "umr-et"


def test_the_form_given_is_the_form_recorded(capsys):
    main(["design", "pendulum", "--form", "thesis", "--json"])
    record = _strict(capsys.readouterr().out)
    assert record["form"] == record["params"]["form"] == "thesis"


def test_figures_out_must_be_a_folder_we_can_create(tmp_path, capsys):
    afile = tmp_path / "file.png"
    afile.write_text("x")
    for out, words in (
        (str(afile), "not a folder"),
        ("/dev/null", "not a folder"),
        (str(tmp_path / "missing" / "sub"), "parent"),
        ("", "must name a folder"),
        ("   ", "must name a folder"),
    ):
        record = _error(capsys, ["figures", "2", "--out", out], 2)
        assert record["key"] == "--out" and words in record["allowed"]
    assert not (tmp_path / "missing").exists() and afile.read_text() == "x"


@pytest.mark.parametrize(
    "sets",
    [
        ("x_bar=1e-300,1e-300", "x0=0,0"),
        ("x_bar=1e308,1e308",),
        ("u_max=1e6",),
        ("x_bar=1e-5,1e-5", "x0=0,0"),
    ],
)
@pytest.mark.parametrize("case", ["saturation-demo", "et-example"])
def test_ill_scaled_settings_are_bad_input_not_a_crash_or_infeasible(case, sets, capsys):
    argv = ["design", case]
    for s in sets:
        argv += ["--set", s]
    record = _error(capsys, argv, 2)
    assert record["key"] in {"x_bar", "u_max", "x0"}


def test_u_max_in_range_relaxes_and_w_max_has_a_documented_floor(capsys):
    for case in ("saturation-demo", "pendulum", "et-example"):
        # solved (exit 0 certified, 4 solved but not certified), never 3 "infeasible"
        assert main(["design", case, "--set", "u_max=5000", "--json"]) in (0, 4), case
        assert _strict(capsys.readouterr().out)["feasible"] is True
    record = _error(capsys, ["design", "et-example", "--set", "w_max=1e-12"], 2)
    assert record["key"] == "w_max" and "0.0001" in record["allowed"]


def test_simulate_uses_the_controller_parameter(capsys):
    argv = ["simulate", "pendulum", "--set", "t_final=1", "--json"]
    assert main([*argv, "--set", "controller=linear"]) == 0
    by_param = _strict(capsys.readouterr().out)
    assert main([*argv, "--controller", "linear"]) == 0
    by_flag = _strict(capsys.readouterr().out)
    assert by_param["controller"] == by_flag["controller"] == "linear"
    assert by_param["params"]["controller"] == "linear" and by_param["metrics"] == by_flag["metrics"]
    assert main([*argv, "--controller", "ism"]) == 0
    assert _strict(capsys.readouterr().out)["metrics"] != by_flag["metrics"]
    record = _error(capsys, [*argv[:-1], "--set", "controller=linear", "--controller", "ism"], 2)
    assert record["key"] == "--controller"


@pytest.mark.parametrize("name", ["saturation-demo", "pendulum", "ip-example", "et-example"])
def test_every_json_output_is_strict(name, capsys):
    assert main(["simulate", name, "--set", "t_final=0.5", "--json"]) == 0
    _strict(capsys.readouterr().out)
    record = _error(capsys, ["simulate", name, "--set", "t_final=nan"], 2)
    assert record["key"] == "t_final"


def test_emit_writes_nan_and_inf_as_null(capsys):
    import numpy as np

    from ccbook.cli import emit

    emit({"a": float("nan"), "b": np.array([np.inf, 1.0]), "c": np.float64(2.0)})
    assert _strict(capsys.readouterr().out) == {"a": None, "b": [None, 1.0], "c": 2.0}


@pytest.mark.parametrize("solver", ["BOGUS", "MOSEK", "OSQP", "HIGHS"])
@pytest.mark.parametrize("name", ["saturation-demo", "pendulum", "ip-example", "et-example"])
def test_an_unusable_solver_is_bad_input_listing_the_usable_ones(name, solver, capsys):
    record = _error(capsys, ["design", name, "--solver", solver], 2)
    assert record["key"] == "solver" and "CLARABEL" in record["allowed"] and "SCS" in record["allowed"]


@pytest.mark.parametrize("name", ["saturation-demo", "pendulum", "ip-example", "et-example"])
def test_every_case_honours_the_solver(name, monkeypatch):
    from ccbook.cases import get_case
    from ccbook.lmi._program import LmiProgram

    seen = []
    solve = LmiProgram.solve

    def spy(self, values, solver="CLARABEL", **kwargs):
        seen.append(solver)  # record what reached the program, then solve as usual (fast)
        return solve(self, values, "CLARABEL", **kwargs)

    monkeypatch.setattr(LmiProgram, "solve", spy)
    case = get_case(name)
    case.design({}, solver="clarabel")
    assert seen and set(seen) == {"CLARABEL"}
    seen.clear()
    for solver in ("BOGUS", "SCS"):  # SCS solves LMIs but cannot certify a design: refused before a solve
        with pytest.raises(InvalidInput, match="solver") as info:
            case.design({}, solver=solver)
        assert info.value.argument == "solver" and "CLARABEL" in info.value.problem
    assert not seen


@pytest.mark.parametrize(
    "sets, words",
    [
        (("x0=0.1",), "needs 2 comma-separated numbers"),
        (("u_max=1", "u_max=2"), "given twice"),
        (("u_max=１",), "must be a number"),
        (("u_max=1_0",), "must be a number"),
    ],
)
def test_set_values_are_read_strictly(sets, words, capsys):
    argv = ["design", "saturation-demo"]
    for s in sets:
        argv += ["--set", s]
    record = _error(capsys, argv, 2)
    assert words in record["message"]


def test_json_errors_carry_kind_key_value_allowed_hint(capsys):
    record = _error(capsys, ["design", "saturation-demo", "--set", "u_max=-2"], 2)
    assert record["kind"] == "bad_input" and record["key"] == "u_max" and record["value"] == "-2"
    assert record["allowed"] == "must be > 0"
    record = _error(capsys, ["design", "saturation-demo", "--set", "u_max=0.3"], 3)
    assert record["kind"] == "infeasible" and record["value"]["u_max"] == [0.3] and record["hint"]
    record = _error(capsys, ["nonsense"], 2)
    assert record["kind"] == "bad_input"


def test_cases_json_lists_type_default_range_and_slider(capsys):
    from ccbook.cases import CASES

    assert main(["cases", "--json"]) == 0
    listing = _strict(capsys.readouterr().out)
    for name, cls in CASES.items():
        assert set(listing[name]["params"]) == {p.name for p in cls.params}
        for p in cls.params:
            row = listing[name]["params"][p.name]
            assert row["type"] == p.kind and set(row["range"]) == {"low", "high", "closed"}
            assert row["range"]["low"] == p.low and row["range"]["high"] == p.high
            assert (row["slider"] is None) == (p.slider is None)
    u = listing["saturation-demo"]["params"]["u_max"]
    assert u["default"] == 1.0 and u["slider"] == {"min": 0.3, "max": 3.0, "step": 0.05}


def test_design_text_names_the_verdict_and_every_hypothesis(capsys):
    assert main(["design", "saturation-demo"]) == 0
    out = capsys.readouterr().out
    assert "CERTIFIED" in out.splitlines()[0] and "NOT CERTIFIED" not in out
    for name in ("LMI decrease", "sector_region", "x0_in_safe_set", "safe_set_in_constraints"):
        assert f"ok    {name}:" in out


def test_solved_but_not_certified_exits_4_with_the_failed_hypothesis(capsys):
    # the printed (23a) is solved, but the valid (23a) fails at its point
    assert main(["design", "pendulum", "--set", "form=thesis", "--json"]) == 4
    out = json.loads(capsys.readouterr().out)
    assert out["feasible"] is True and out["certified"] is False
    rows = {h["name"]: h for h in out["hypotheses"]}
    assert set(rows["x0_in_safe_set"]) == {"name", "passed", "value", "meaning"}
    assert not rows["valid (23a) at the printed-form point"]["passed"]
    assert main(["design", "pendulum", "--set", "form=thesis"]) == 4
    first = capsys.readouterr().out.splitlines()[0]
    assert "NOT CERTIFIED" in first and "valid (23a) at the printed-form point" in first
    # every case: 0 exactly when certified, 4 when solved but not certified
    from ccbook import get_case

    case = get_case("ip-example")
    certified = case.design(case.parse({})).certified
    assert main(["design", "ip-example"]) == (0 if certified else 4)
    assert ("NOT CERTIFIED" in capsys.readouterr().out) is not certified


def test_figures_index_names_thesis_numbers_and_captions(tmp_path):
    from ccbook.studies._figures import thesis_number
    from ccbook.thesis._figures import CAPTIONS, chapter_of

    out = tmp_path / "folder"  # created if missing (its parent must exist)
    assert main(["figures", "3", "--out", str(out)]) == 0
    index = (out / "index.md").read_text()
    for number in range(5, 14):
        assert f"| Figure {number} | {CAPTIONS[number]}" in index
    assert thesis_number("fig08_error") == 8 and thesis_number("et_updates") is None
    assert chapter_of(13) == 3 and chapter_of(42) == 8
    rows = [line for line in index.splitlines() if line.startswith("| [")]
    assert len(rows) == len(list(out.glob("*.png")))


def test_bench_has_the_falsify_figure():
    from ccbook.studies._bench import bench_falsify

    row = bench_falsify(12, case="saturation-demo")
    assert row["runs"] == 12 and row["t_final"] == 10.0 and row["seconds"] > 0
    assert row["target_s"] == pytest.approx(60.0 * 12 / 2000)  # a case off the table: 2,000 runs in 60 s
    assert sum(row["violations"].values()) == 0


def test_the_compile_figures_come_from_two_fresh_processes_sharing_one_cache(monkeypatch):
    from ccbook.studies import _compile_bench as compile_bench

    probe = (
        "import os; cache = os.environ['NUMBA_CACHE_DIR']; print(len(os.listdir(cache))); "
        "open(os.path.join(cache, 'x'), 'w').close()"
    )
    monkeypatch.setattr(compile_bench, "_PROBE", probe)
    out = compile_bench.compile_times(timeout=60)
    assert out["compile_s"] == 0 and out["load_s"] == 1  # the first finds an empty cache, the second its file
    assert out["targets"] == {"compile_s": 10.0, "load_s": 0.5}


def test_bench_refuses_a_negative_attack_before_any_work(capsys):
    assert main(["bench", "saturation-demo", "--falsify-runs", "-1"]) == 2
    assert "--falsify-runs" in capsys.readouterr().err


def test_design_records_are_strict_json_and_never_round_a_failure_up():
    import numpy as np

    from ccbook.lmi._record import Check, Design, Margin

    design = Design(
        "demo",
        "valid",
        {"R": np.eye(2)},
        margins={"a": Margin("a", -1.0, -5e-7, True, True)},
        checks={"t": Check("t", False, -np.inf, "a margin program with no solution")},
    )
    out = design.to_dict()
    assert out["feasible"] and not out["certified"]
    assert out["hypotheses"][-1] == {
        "name": "t",
        "passed": False,
        "value": None,
        "meaning": out["hypotheses"][-1]["meaning"],
    }
    json.dumps(out, allow_nan=False)
