"""The command line: ``python -m ccbook cases|design|simulate|falsify|figures|bench`` (see the README).

Exit status: 0 success (for ``design``: certified); 2 bad input (unknown case, key or value, an
unusable solver, a request above a limit of :mod:`ccbook.limits`), one line on stderr; 3 infeasible
design, one line naming the case, the parameters and a hint; 4 solved but not certified (``design``: a
named hypothesis fails; ``falsify``: a violation was found). Never a traceback for these. With
``--json`` an error is also a JSON object on stdout (:meth:`ccbook.errors.CcbookError.to_dict`), and
every JSON output is strict (NaN and infinities are written as null).
"""

from __future__ import annotations

import argparse
import sys

from ccbook.cases import CASES, case_names, get_case
from ccbook.cli_course import COURSE_COMMANDS, add_course_commands
from ccbook.cli_io import (
    EXIT_CODES,
    EXIT_NOT_CERTIFIED,
    EXIT_OK,
    Parser,
    emit,
    fail,
    out_dir,
    overrides,
)
from ccbook.errors import CcbookError, InvalidInput

__all__ = ["main", "emit", "fail", "EXIT_CODES"]


def _cmd_cases(args) -> int:
    if args.json:
        listing = {
            name: {
                "chapter": CASES[name].chapter,
                "title": CASES[name].title,
                "forms": list(CASES[name].forms),
                "controllers": list(CASES[name].controllers),
                "params": {p.name: p.to_dict() for p in CASES[name].params},
            }
            for name in case_names()
        }
        emit(listing)
        return EXIT_OK
    for name in case_names():
        cls = CASES[name]
        print(f"{name}  (chapter {cls.chapter}): {cls.title}")
        print(f"  forms: {', '.join(cls.forms)}; controllers: {', '.join(cls.controllers)}")
        for p in cls.params:
            print(f"    {p.name} = {p.default!s:<14} {p.doc}")
    return EXIT_OK


def _cmd_design(args) -> int:
    from ccbook.lmi.solvers import check_solver

    case = get_case(args.case)
    params = case.parse(overrides(args.set))
    form = case.check_form(args.form or params.get("form"))
    design = case.design(params, form=form, solver=check_solver(args.solver))
    record = {"case": case.name, "params": params, **design.to_dict(), "form": form}
    status = EXIT_OK if design.certified else EXIT_NOT_CERTIFIED
    if args.json:
        emit(record)
        return status
    failed = design.failures()
    verdict = "CERTIFIED" if design.certified else "NOT CERTIFIED (fails: " + ", ".join(failed) + ")"
    print(f"{case.name}: form {form}, solver {design.solver}, {record['solve_ms']:.1f} ms: {verdict}")
    for key, mat in design.matrices.items():
        print(f"  {key} = {mat.round(6).tolist()}")
    print("  hypotheses:")
    for row in design.hypotheses():
        value = "—" if row["value"] is None else f"{row['value']:.6g}"
        print(f"    {'ok   ' if row['passed'] else 'FAILS'} {row['name']}: {value} ({row['meaning']})")
    return status


def _cmd_falsify(args) -> int:
    from ccbook.falsification import falsify

    case = get_case(args.case)
    report = falsify(case, args.runs, args.seed, params=overrides(args.set), replay=args.replay)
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
            f"excesses that shrink with dt (integration error) {row['integration']}"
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
    print(
        f"  {'NO VIOLATION' if not found else f'{found} VIOLATIONS'}"
        + ("" if not found else "; replay one with --replay ID and the same --set")
    )
    return EXIT_NOT_CERTIFIED if found else EXIT_OK


def _cmd_simulate(args) -> int:
    case = get_case(args.case)
    given = overrides(args.set)
    params = case.parse(given)
    chosen = args.controller
    if "controller" in given:  # a case whose panel toggles the controller has it as a parameter
        if chosen is not None and chosen != params["controller"]:
            raise InvalidInput(
                "--controller",
                chosen,
                f"contradicts --set controller={params['controller']}",
                hint="give one",
            )
        chosen = params["controller"]
    controller = case.check_controller(chosen)
    if "controller" in params:
        params = case.parse(dict(params, controller=controller))
    traj, metrics = case.simulate(params, controller)
    record = {
        "case": case.name,
        "controller": controller,
        "params": params,
        "t_final": float(traj.t[-1]),
        "dt": traj.dt,
        "metrics": metrics,
    }
    if args.json:
        emit(record)
    else:
        print(f"{case.name} with {controller}: {traj.t[-1]:.3g} s at dt = {traj.dt:g}")
        for key, value in metrics.items():
            print(f"  {key}: {value}")
    return EXIT_OK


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
    from ccbook.figures import write_figures

    out = out_dir(args.out)
    try:
        rows = write_figures(chapters, out)
    except OSError as exc:
        raise InvalidInput("--out", str(out), f"cannot be written ({exc.strerror or exc})") from None
    counterparts = sum(r["figure"] is not None for r in rows)
    print(f"{len(rows)} figures ({counterparts} thesis counterparts) in {out}; index: {out / 'index.md'}")
    return EXIT_OK


def _cmd_bench(args) -> int:
    from ccbook.bench import bench_case, bench_engine, bench_falsify, check_runs

    runs = check_runs(args.runs)
    names = [get_case(args.case).name] if args.case else case_names()
    report = {"engine": bench_engine(runs), "cases": {n: bench_case(n, runs) for n in names}}
    if args.falsify_runs and "pendulum" in names:
        report["falsify"] = bench_falsify(args.falsify_runs)
    if args.json:
        emit(report)
        return EXIT_OK
    eng = report["engine"]
    print(
        f"engine: 10 s Euler run, 3-state saturated loop: {eng['simulate_ms']:.1f} ms "
        f"(target {eng['target_ms']:.0f} ms)"
    )
    if "falsify" in report:
        f = report["falsify"]
        print(
            f"falsify: {f['runs']} pendulum runs of {f['t_final']:g} s ({f['reference_runs']} also by the "
            f"RK4 reference): {f['seconds']:.1f} s (target {f['target_s']:.0f} s), "
            f"violations {f['violations']}"
        )
    for name, row in report["cases"].items():
        print(f"{name} (medians over {row['runs']} runs):")
        targets = row["targets"]
        for key, value in row.items():
            if key not in ("runs", "targets"):
                goal = f"   target {targets[key]:g}" if key in targets else ""
                print(f"  {key:<24} {value:10.2f}{goal}")
    return EXIT_OK


def _parser() -> argparse.ArgumentParser:
    parser = Parser(prog="python -m ccbook", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    p = sub.add_parser("cases", help="the case names and their parameters")
    p.add_argument("--json", action="store_true")
    for name, helptext in (
        ("design", "solve a case's design and re-check it"),
        ("simulate", "simulate a case in closed loop"),
    ):
        p = sub.add_parser(name, help=helptext)
        p.add_argument("case")
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
        p.add_argument("--json", action="store_true")
        if name == "design":
            p.add_argument("--form", default=None)
            p.add_argument("--solver", default="CLARABEL")
        else:
            p.add_argument("--controller", default=None)
    p = sub.add_parser("falsify", help="attack a case's design with vectorised worst-case simulations")
    p.add_argument("case")
    p.add_argument("--runs", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--replay", default=None, metavar="ID")
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("figures", help="write every figure of a chapter as PNG")
    p.add_argument("chapter")
    p.add_argument(
        "--out", required=True, help="folder for the PNGs (created if missing; its parent must exist)"
    )
    p.add_argument("--json", action="store_true")
    add_course_commands(sub)
    p = sub.add_parser("bench", help="speed figures (README, Conventions: Speed)")
    p.add_argument("case", nargs="?")
    p.add_argument("--json", action="store_true")
    p.add_argument("--runs", type=int, default=20, help="repetitions per figure, 1 to 1000")
    p.add_argument("--falsify-runs", type=int, default=10_000, help="pendulum falsify runs (0: skip)")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    commands = {
        "cases": _cmd_cases,
        "design": _cmd_design,
        "simulate": _cmd_simulate,
        "falsify": _cmd_falsify,
        "figures": _cmd_figures,
        "bench": _cmd_bench,
        **COURSE_COMMANDS,
    }
    argv = list(sys.argv[1:] if argv is None else argv)
    as_json = "--json" in argv
    try:
        args = _parser().parse_args(argv)
        return commands[args.command](args)
    except CcbookError as exc:
        return fail(exc, as_json)
