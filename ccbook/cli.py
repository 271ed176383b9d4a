"""The command line: ``python -m ccbook cases|design|simulate|falsify|figures|bench`` (see the README).

Exit status: 0 success (for ``design``: certified); 2 bad input (unknown case, key or value), one line
on stderr; 3 infeasible design, one line naming the case, the parameters and a hint; 4 solved but not
certified (``design``: a named hypothesis fails; ``falsify``: a violation was found). Never a traceback
for these.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ccbook.cases import CASES, case_names, get_case
from ccbook.errors import InfeasibleDesign, InvalidInput

__all__ = ["main"]

EXIT_OK, EXIT_BAD_INPUT, EXIT_INFEASIBLE, EXIT_NOT_CERTIFIED = 0, 2, 3, 4


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 2."""

    def error(self, message):
        raise InvalidInput("command line", " ".join(sys.argv[1:]), message)


def _overrides(pairs: list[str]) -> dict[str, str]:
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise InvalidInput("--set", pair, "must be KEY=VALUE")
        out[key.strip()] = value.strip()
    return out


def _cmd_cases(args) -> int:
    if args.json:
        listing = {
            name: {
                "chapter": CASES[name].chapter,
                "title": CASES[name].title,
                "forms": list(CASES[name].forms),
                "controllers": list(CASES[name].controllers),
                "params": {p.name: {"default": p.default, "doc": p.doc} for p in CASES[name].params},
            }
            for name in case_names()
        }
        print(json.dumps(listing, indent=2))
        return EXIT_OK
    for name in case_names():
        cls = CASES[name]
        print(f"{name}  (chapter {cls.chapter}): {cls.title}")
        print(f"  forms: {', '.join(cls.forms)}; controllers: {', '.join(cls.controllers)}")
        for p in cls.params:
            print(f"    {p.name} = {p.default!s:<14} {p.doc}")
    return EXIT_OK


def _cmd_design(args) -> int:
    case = get_case(args.case)
    params = case.parse(_overrides(args.set))
    form = case.check_form(args.form or params.get("form"))
    design = case.design(params, form=form, solver=args.solver)
    record = {"case": case.name, "params": params, **design.to_dict(), "form": form}
    status = EXIT_OK if design.certified else EXIT_NOT_CERTIFIED
    if args.json:
        print(json.dumps(record, indent=2))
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
    from ccbook.falsify import falsify

    case = get_case(args.case)
    report = falsify(case, args.runs, args.seed, params=_overrides(args.set), replay=args.replay)
    found = sum(report["violations"].values())
    if args.json:
        print(json.dumps(report, indent=2, allow_nan=False))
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
    params = case.parse(_overrides(args.set))
    controller = case.check_controller(args.controller)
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
        print(json.dumps(record, indent=2))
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

    out = _out_dir(args.out)
    rows = write_figures(chapters, out)
    counterparts = sum(r["figure"] is not None for r in rows)
    print(f"{len(rows)} figures ({counterparts} thesis counterparts) in {out}; index: {out / 'index.md'}")
    return EXIT_OK


def _cmd_bench(args) -> int:
    from ccbook.bench import bench_case, bench_engine, bench_falsify

    names = [get_case(args.case).name] if args.case else case_names()
    report = {"engine": bench_engine(args.runs), "cases": {n: bench_case(n, args.runs) for n in names}}
    if args.falsify_runs and "pendulum" in names:
        report["falsify"] = bench_falsify(args.falsify_runs)
    if args.json:
        print(json.dumps(report, indent=2))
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


def _cmd_sweep(args) -> int:
    from ccbook.sweep import parse_axis, sweep
    from ccbook.views.plotting import book_style, new_figure
    from ccbook.views.sweep import plot_feasibility_map

    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise InvalidInput("--out", args.out, "must name a .csv file (the map's PNG is written beside it)")
    if not out.parent.is_dir():
        raise InvalidInput("--out", args.out, "its folder does not exist")
    x, y = parse_axis(args.x), parse_axis(args.y)
    executor, client = None, None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler, timeout="10s")
        executor = client.get_executor()
    try:
        result = sweep(
            args.case,
            x,
            y,
            params=_overrides(args.set),
            executor=executor,
            workers=args.workers,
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
    print(
        f"{result.case}: {int(result.certified.sum())} of {n} cells certified, "
        f"{int(result.feasible.sum())} feasible, {len(result.errors)} errors; "
        f"wrote {out} and {out.with_suffix('.png')}"
    )
    return EXIT_OK


def _cmd_html(args) -> int:
    from ccbook.export import export_html

    folder = Path(args.notebooks) if args.notebooks else Path(__file__).resolve().parents[1] / "notebooks"
    if not folder.is_dir():
        raise InvalidInput("--notebooks", str(folder), "is not a folder", hint="pass --notebooks DIR")
    names = args.only or sorted(p.name for p in folder.glob("*.ipynb"))
    paths = [folder / name for name in names]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        raise InvalidInput("notebook", missing[0], "does not exist")
    out = _out_dir(args.out)
    report = export_html(paths, out)
    failed = [name for name, row in report.items() if row["error"]]
    for row in report.values():
        print(
            f"{out / row['html']}  ({row['seconds']} s{', FAILED: ' + row['error'] if row['error'] else ''})"
        )
    print(out / "index.html")
    return EXIT_INFEASIBLE if failed else EXIT_OK


def _cmd_course(args) -> int:
    from ccbook.course import build_course, grade

    if args.action == "build":
        folder = Path(args.notebooks) if args.notebooks else Path(__file__).resolve().parents[1] / "notebooks"
        names = args.only or sorted(p.name for p in folder.glob("[0-9][0-9]_*.ipynb"))
        paths = [folder / name for name in names]
        missing = [str(p) for p in paths if not p.is_file()]
        if missing:
            raise InvalidInput("notebook", missing[0], "does not exist")
        for name, path in build_course(paths, _out_dir(args.course)).items():
            print(f"{name}: student version {path}")
        return EXIT_OK
    if not args.submissions:
        raise InvalidInput("--submissions", None, "is required for `course grade`")
    rows = grade(Path(args.course), Path(args.submissions))
    for row in rows:
        print(f"{row['assignment']}  {row['student']}  {row['score']:g} / {row['max_score']:g}")
    print(Path(args.course) / "scores.md")
    return EXIT_OK


def _out_dir(text: str) -> Path:
    """The output folder of ``figures`` and ``html``: created if missing, never a file."""
    if not str(text).strip():
        raise InvalidInput("--out", text, "must name a folder")
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise InvalidInput("--out", text, "exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InvalidInput("--out", text, f"cannot be created ({exc.strerror})") from None
    return out


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m ccbook", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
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
    p.add_argument("--out", required=True)
    p = sub.add_parser("course", help="nbgrader: build the course folder, or autograde submissions")
    p.add_argument("action", choices=("build", "grade"))
    p.add_argument("--course", required=True, metavar="DIR")
    p.add_argument("--notebooks", default=None, metavar="DIR", help="source notebooks (build)")
    p.add_argument("--submissions", default=None, metavar="DIR", help="<student>/<notebook>.ipynb (grade)")
    p.add_argument("--only", action="append", default=[], metavar="NOTEBOOK", help="build only this file")
    p = sub.add_parser("html", help="every notebook executed and exported to HTML, with an index page")
    p.add_argument("--out", required=True)
    p.add_argument("--notebooks", default=None, metavar="DIR")
    p.add_argument("only", nargs="*", metavar="NOTEBOOK", help="file names in that folder (default: all)")
    p = sub.add_parser("sweep", help="feasibility map of a case over two parameters (CSV and PNG)")
    p.add_argument("case")
    p.add_argument("--x", required=True, metavar="KEY=LO:HI:N")
    p.add_argument("--y", required=True, metavar="KEY=LO:HI:N")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, default=2)
    group.add_argument("--scheduler", default=None, metavar="ADDRESS")
    p.add_argument("--out", required=True, metavar="FILE.csv")
    p = sub.add_parser("bench", help="speed figures (README, Conventions: Speed)")
    p.add_argument("case", nargs="?")
    p.add_argument("--json", action="store_true")
    p.add_argument("--runs", type=int, default=20)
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
        "sweep": _cmd_sweep,
        "html": _cmd_html,
        "course": _cmd_course,
    }
    try:
        args = _parser().parse_args(argv)
        return commands[args.command](args)
    except InvalidInput as exc:
        print(f"ccbook: bad input: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except InfeasibleDesign as exc:
        print(f"ccbook: infeasible: {exc}", file=sys.stderr)
        return EXIT_INFEASIBLE
