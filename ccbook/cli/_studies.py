"""The command line's studies of a case: ``falsify``, ``figures``, ``sweep`` and ``bench``.

``falsify`` attacks a design with vectorised worst-case runs (:mod:`ccbook.studies.falsification`; exit
status 4 when a violation is found), ``figures`` writes every figure of a chapter with its thesis caption
(:mod:`ccbook.studies._figures`), ``sweep`` writes a feasibility map (CSV and PNG,
:mod:`ccbook.studies._sweeps`), ``bench`` prints the speed figures (:mod:`ccbook.studies._bench`). Each
handler takes the parsed arguments and returns the exit status; errors are ccbook errors, turned into exit
statuses by :func:`ccbook.cli._main.main`. The studies are imported when their command runs, so that
``import ccbook.cli`` stays light.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ccbook.cases import CASES, case_names, get_case
from ccbook.cli._io import EXIT_NOT_CERTIFIED, EXIT_OK, emit, out_dir, overrides
from ccbook.errors import InvalidInput

__all__ = ["COMMANDS"]


def _cmd_falsify(args) -> int:
    from ccbook.studies.falsification import falsify

    case = get_case(args.case)
    report = falsify(case, args.runs, args.seed, setting=overrides(args.set), replay=args.replay)
    found = sum(report["violations"].values())
    if args.json:
        emit(report)
        return EXIT_NOT_CERTIFIED if found else EXIT_OK
    verdict = (
        "CERTIFIED"
        if report["certified"]
        else "NOT CERTIFIED (" + ", ".join(report["failed_hypotheses"]) + ")"
    )
    print(
        f"{case.name}: design {verdict}; {report['runs']} runs, seed {report['seed']}, "
        f"{report['t_final']:g} s at dt = {report['dt']:g}, {report['seconds']:.1f} s"
    )
    tol = report["tolerances"]
    print("  tolerances: " + ", ".join(f"{k} {v:g}" for k, v in tol.items()))
    for part in ("engine", "reference"):
        if part not in report:
            continue
        row = report[part]
        print(
            f"  {part} ({row['runs']} runs): violations {row['violations']}; "
            f"excesses that shrink with dt (integration error) {row['integration']}; "
            f"chattering in ideal sliding {row['chattering']}"
        )
        for kind, worst in row["worst"].items():
            if row["violations"].get(kind):
                print(
                    f"    worst {kind}: excess {worst['excess']:.4g} in run {worst['id']} "
                    f"(start {worst['start']}, w {worst['disturbance']}, theta {worst['theta']})"
                )
        for kind, examples in row["shrinking_examples"].items():
            e = examples[0]["excess_dt_dt2_dt4"]
            print(
                f"    {kind} excess at dt, dt/2, dt/4: {e[0]:.3g}, {e[1]:.3g}, {e[2]:.3g} "
                f"(run {examples[0]['id']})"
            )
    if "ivp" in report:
        held = report["ivp"]
        print(
            f"  solve_ivp, input held ({held['runs']} runs): violations {held['violations']}, "
            f"undecided {held['undecided']}; largest level difference {held['largest_level_difference']}"
        )
    print(
        f"  {'NO VIOLATION' if not found else f'{found} VIOLATIONS'}"
        + ("" if not found else "; replay one with --replay ID and the same --set")
    )
    return EXIT_NOT_CERTIFIED if found else EXIT_OK


def _cmd_figures(args) -> int:
    chapters = sorted({cls.chapter for cls in CASES.values()})
    if args.chapter != "all":
        try:
            chapter = int(args.chapter)
        except ValueError:
            raise InvalidInput("CHAPTER", args.chapter, "must be a chapter number or 'all'") from None
        if chapter not in chapters:
            raise InvalidInput(
                "CHAPTER",
                chapter,
                "has no figures yet",
                hint="chapters with figures: " + ", ".join(map(str, chapters)),
            )
        chapters = [chapter]
    from ccbook.studies._figures import write_figures

    out = out_dir(args.out)
    try:
        rows = write_figures(chapters, out)
    except OSError as exc:
        raise InvalidInput("--out", str(out), f"cannot be written ({exc.strerror or exc})") from None
    counterparts = sum(r["figure"] is not None for r in rows)
    print(f"{len(rows)} figures ({counterparts} thesis counterparts) in {out}; index: {out / 'index.md'}")
    return EXIT_OK


def _cmd_bench(args) -> int:
    from ccbook.studies._bench import FALSIFY, bench_case, bench_engine, bench_falsify, check_runs

    runs = check_runs(args.runs)
    if args.falsify_runs < 0:
        raise InvalidInput(
            "--falsify-runs", args.falsify_runs, "must be 0 (skip) or a positive number of runs"
        )
    names = [get_case(args.case).name] if args.case else case_names()
    report = {"engine": bench_engine(runs), "cases": {n: bench_case(n, runs) for n in names}}
    attacks = [n for n in FALSIFY if n in names] if args.falsify_all else ["pendulum"] * ("pendulum" in names)
    if args.falsify_runs and attacks:
        report["falsify"] = [
            bench_falsify(args.falsify_runs if name == "pendulum" else None, name) for name in attacks
        ]
    if args.compile:
        from ccbook.studies._compile_bench import compile_times

        report["compile"] = compile_times()
    if args.json:
        emit(report)
        return EXIT_OK
    _print_bench(report)
    return EXIT_OK


def _print_bench(report: dict) -> None:
    """The bench report as text: the engine, the attacks, numba's one-off costs, then each case."""
    eng = report["engine"]
    print(
        f"engine: 10 s Euler run, 3-state saturated loop: {eng['simulate_ms']:.1f} ms "
        f"(target {eng['target_ms']:.0f} ms)"
    )
    for f in report.get("falsify", []):
        print(
            f"falsify: {f['runs']} {f['case']} runs of {f['t_final']:g} s ({f['reference_runs']} also by the "
            f"RK4 reference): {f['seconds']:.1f} s (target {f['target_s']:.0f} s), "
            f"violations {f['violations']}"
        )
    if "compile" in report:
        c, goal = report["compile"], report["compile"]["targets"]
        print(
            f"numba, every kernel: first compile {c['compile_s']:.1f} s (target {goal['compile_s']:g}), "
            f"load from the cache {c['load_s']:.2f} s (target {goal['load_s']:g})"
        )
    for name, row in report["cases"].items():
        print(f"{name} (medians over {row['runs']} runs):")
        targets = row["targets"]
        for key, value in row.items():
            if key not in ("runs", "targets"):
                goal = f"   target {targets[key]:g}" if key in targets else ""
                print(f"  {key:<24} {value:10.2f}{goal}")


def _sweep_out(text: str) -> Path:
    """The CSV path of ``sweep --out``, checked with its PNG sibling before any cell is solved."""
    out = Path(text)
    if out.suffix.lower() != ".csv":
        raise InvalidInput("--out", text, "must name a .csv file (the map's PNG is written beside it)")
    if not out.parent.is_dir():
        raise InvalidInput("--out", text, "its folder does not exist")
    for path in (out, out.with_suffix(".png")):
        if path.is_dir():
            raise InvalidInput("--out", text, f"{path} is a folder: the sweep writes a file there")
    return out


#: seconds ``sweep --scheduler`` waits for the scheduler to answer
SCHEDULER_TIMEOUT = 5


def _scheduler(text: str) -> str:
    """``--scheduler``: a ``PROTOCOL://HOST:PORT`` address that accepts a connection, checked at once."""
    import socket

    from distributed.comm.addressing import parse_address, parse_host_port

    allowed = "must be a dask scheduler's address PROTOCOL://HOST:PORT, e.g. tcp://127.0.0.1:8786"
    try:
        _, location = parse_address(text.strip(), strict=True)
        host, port = parse_host_port(location)
    except (ValueError, TypeError) as exc:
        raise InvalidInput("--scheduler", text, f"{allowed} ({exc})") from None
    try:
        socket.create_connection((host, port), timeout=SCHEDULER_TIMEOUT).close()
    except OSError as exc:
        raise InvalidInput(
            "--scheduler", text, f"cannot be reached at {host}:{port} ({exc.strerror or exc})", hint=allowed
        ) from None
    return text.strip()


def _cmd_sweep(args) -> int:
    from ccbook._validation import as_count
    from ccbook.studies._sweeps import MAX_WORKERS, parse_axis, sweep
    from ccbook.views._sweep import plot_feasibility_map
    from ccbook.views.plotting import book_style, new_figure

    out = _sweep_out(args.out)
    workers = as_count("--workers", 2 if args.workers is None else args.workers, 1, MAX_WORKERS)
    scheduler = None if args.scheduler is None else _scheduler(args.scheduler)
    x, y = parse_axis(args.x, "--x"), parse_axis(args.y, "--y")
    executor, client = None, None
    if scheduler:
        from distributed import Client

        try:
            client = Client(scheduler, timeout=f"{SCHEDULER_TIMEOUT}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InvalidInput(
                "--scheduler", scheduler, f"cannot be used as a dask scheduler ({exc})"
            ) from None
        executor = client.get_executor()
    try:
        result = sweep(
            args.case,
            x,
            y,
            setting=overrides(args.set),
            executor=executor,
            workers=workers,
            progress=True,
        )
    finally:
        if client is not None:
            client.close()
    result.to_csv(out)
    with book_style():
        fig, ax = new_figure(figsize=(6.0, 4.0), layout="constrained")
        plot_feasibility_map(ax, result)
        fig.savefig(out.with_suffix(".png"), dpi=120)
    n = result.feasible.size
    summary = {
        "case": result.case,
        "cells": n,
        "certified": int(result.certified.sum()),
        "feasible": int(result.feasible.sum()),
        "errors": len(result.errors),
        "csv": str(out),
        "png": str(out.with_suffix(".png")),
    }
    if args.json:
        emit(summary)
        return EXIT_OK
    print(
        f"{result.case}: {summary['certified']} of {n} cells certified, {summary['feasible']} feasible, "
        f"{summary['errors']} errors; wrote {out} and {summary['png']}"
    )
    return EXIT_OK


def _add_falsify(sub) -> None:
    p = sub.add_parser("falsify", help="attack a case's design with vectorised worst-case simulations")
    p.add_argument("case")
    p.add_argument("--runs", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--replay", default=None, metavar="ID")
    p.add_argument("--json", action="store_true")


def _add_figures(sub) -> None:
    p = sub.add_parser("figures", help="write every figure of a chapter as PNG")
    p.add_argument("chapter")
    p.add_argument(
        "--out", required=True, help="folder for the PNGs (created if missing; its parent must exist)"
    )
    p.add_argument("--json", action="store_true")


def _add_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="feasibility map of a case over two parameters (CSV and PNG)")
    p.add_argument("case")
    p.add_argument("--x", required=True, metavar="KEY=LO:HI:N")
    p.add_argument("--y", required=True, metavar="KEY=LO:HI:N")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, default=None, help="local worker processes (default 2)")
    group.add_argument("--scheduler", default=None, metavar="ADDRESS")
    p.add_argument("--out", required=True, metavar="FILE.csv")
    p.add_argument("--json", action="store_true", help="a JSON summary (and a JSON error object)")


def _add_bench(sub) -> None:
    p = sub.add_parser("bench", help="speed figures (README, Conventions: Speed)")
    p.add_argument("case", nargs="?")
    p.add_argument("--json", action="store_true")
    p.add_argument("--runs", type=int, default=20, help="repetitions per figure, 1 to 1000")
    p.add_argument("--falsify-runs", type=int, default=10_000, help="pendulum falsify runs (0: skip)")
    p.add_argument(
        "--falsify-all", action="store_true", help="also attack ip-example and the robots (2,000 runs each)"
    )
    p.add_argument(
        "--compile",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="numba's first compile and cache load of every kernel, in fresh processes (minutes)",
    )


#: command name → (add its sub-parser, its handler)
COMMANDS = {
    "falsify": (_add_falsify, _cmd_falsify),
    "figures": (_add_figures, _cmd_figures),
    "sweep": (_add_sweep, _cmd_sweep),
    "bench": (_add_bench, _cmd_bench),
}
