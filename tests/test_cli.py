"""The command line contract (README, "The command line"): output, JSON and exit codes."""

import json
import subprocess
import sys

import pytest

from ccbook.cli import main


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
    assert main(["bench", "saturation-demo", "--json", "--runs", "2"]) == 0
    report = json.loads(capsys.readouterr().out)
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
    from ccbook.figures import thesis_number
    from ccbook.thesis.figures import CAPTIONS, chapter_of

    out = tmp_path / "new" / "folder"
    assert main(["figures", "3", "--out", str(out)]) == 0
    index = (out / "index.md").read_text()
    for number in range(5, 14):
        assert f"| Figure {number} | {CAPTIONS[number]}" in index
    assert thesis_number("fig08_error") == 8 and thesis_number("et_updates") is None
    assert chapter_of(13) == 3 and chapter_of(42) == 8
    rows = [line for line in index.splitlines() if line.startswith("| [")]
    assert len(rows) == len(list(out.glob("*.png")))


def test_bench_has_the_falsify_figure():
    from ccbook.bench import bench_falsify

    row = bench_falsify(12, case="saturation-demo")
    assert row["runs"] == 12 and row["t_final"] == 10.0 and row["seconds"] > 0 and row["target_s"] == 120.0
    assert sum(row["violations"].values()) == 0


def test_design_records_are_strict_json_and_never_round_a_failure_up():
    import numpy as np

    from ccbook.lmi.record import Check, Design, Margin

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
