"""The command line's commands for course use: ``html`` and ``course``.

``html`` executes every notebook into static pages (:mod:`ccbook.teaching.export`), ``course`` builds an
nbgrader course folder and autogrades submissions (:mod:`ccbook.teaching.course`). Each handler takes the
parsed arguments and returns the exit status; errors are ccbook errors, turned into exit statuses by
:func:`ccbook.cli.main.main`.
"""

from __future__ import annotations

from pathlib import Path

from ccbook.cli.io import EXIT_OK, out_dir
from ccbook.errors import InvalidInput

__all__ = ["COMMANDS", "EXIT_FAILED"]

#: exit status of ``html`` when a notebook failed to run (the others are still exported)
EXIT_FAILED = 3

_NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


def _cmd_html(args) -> int:
    from ccbook.teaching.export import export_html

    folder = Path(args.notebooks) if args.notebooks else _NOTEBOOKS
    if not folder.is_dir():
        raise InvalidInput("--notebooks", str(folder), "is not a folder", hint="pass --notebooks DIR")
    names = args.only or sorted(p.name for p in folder.glob("*.ipynb"))
    paths = [folder / name for name in names]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        raise InvalidInput("notebook", missing[0], "does not exist")
    out = out_dir(args.out)
    report = export_html(paths, out)
    failed = [name for name, row in report.items() if row["error"]]
    for row in report.values():
        print(
            f"{out / row['html']}  ({row['seconds']} s{', FAILED: ' + row['error'] if row['error'] else ''})"
        )
    print(out / "index.html")
    return EXIT_FAILED if failed else EXIT_OK


def _cmd_course(args) -> int:
    from ccbook.teaching.course import build_course, grade

    if args.action == "build":
        folder = Path(args.notebooks) if args.notebooks else _NOTEBOOKS
        names = args.only or sorted(p.name for p in folder.glob("[0-9][0-9]_*.ipynb"))
        paths = [folder / name for name in names]
        missing = [str(p) for p in paths if not p.is_file()]
        if missing:
            raise InvalidInput("notebook", missing[0], "does not exist")
        for name, path in build_course(paths, out_dir(args.course)).items():
            print(f"{name}: student version {path}")
        return EXIT_OK
    if not args.submissions:
        raise InvalidInput("--submissions", None, "is required for `course grade`")
    rows = grade(Path(args.course), Path(args.submissions))
    for row in rows:
        print(f"{row['assignment']}  {row['student']}  {row['score']:g} / {row['max_score']:g}")
    print(Path(args.course) / "scores.md")
    return EXIT_OK


def _add_course(sub) -> None:
    p = sub.add_parser("course", help="nbgrader: build the course folder, or autograde submissions")
    p.add_argument("action", choices=("build", "grade"))
    p.add_argument("--course", required=True, metavar="DIR")
    p.add_argument("--notebooks", default=None, metavar="DIR", help="source notebooks (build)")
    p.add_argument("--submissions", default=None, metavar="DIR", help="<student>/<notebook>.ipynb (grade)")
    p.add_argument("--only", action="append", default=[], metavar="NOTEBOOK", help="build only this file")


def _add_html(sub) -> None:
    p = sub.add_parser("html", help="every notebook executed and exported to HTML, with an index page")
    p.add_argument("--out", required=True)
    p.add_argument("--notebooks", default=None, metavar="DIR")
    p.add_argument("only", nargs="*", metavar="NOTEBOOK", help="file names in that folder (default: all)")


#: command name → (add its sub-parser, its handler)
COMMANDS = {"course": (_add_course, _cmd_course), "html": (_add_html, _cmd_html)}
