"""The command line's commands for course use: ``html`` and ``course``.

``html`` executes every notebook into static pages (:mod:`ccbook.teaching._export`), ``course`` builds an
nbgrader course folder and autogrades submissions (:mod:`ccbook.teaching._course`). Each handler takes the
parsed arguments and returns the exit status; errors are ccbook errors, turned into exit statuses by
:func:`ccbook.cli._main.main`.
"""

from __future__ import annotations

from pathlib import Path

from ccbook.cli._io import EXIT_OK, emit, out_dir
from ccbook.errors import InvalidInput

__all__ = ["COMMANDS", "EXIT_FAILED"]

#: exit status of ``html`` when a notebook failed to run (the others are still exported)
EXIT_FAILED = 3

_NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


def _notebooks(folder: str | None, names: list[str], option: str, pattern: str = "*.ipynb") -> list[Path]:
    """The notebooks to use: ``names`` (default: every ``pattern`` file) inside the ``--notebooks`` folder.

    A name is a file name in that folder, never a path out of it (``../README.md``, ``/etc/x``), it ends
    in ``.ipynb`` and the file exists; ``option`` is what an error calls the names.
    """
    root = Path(folder) if folder else _NOTEBOOKS
    if not root.is_dir():
        raise InvalidInput("--notebooks", str(root), "is not a folder", hint="pass --notebooks DIR")
    for name in names:
        if Path(name).name != name or name in ("", ".", "..") or not name.endswith(".ipynb"):
            raise InvalidInput(
                option, name, f"must be the file name of a notebook (*.ipynb) in {root}, not a path"
            )
        if not (root / name).is_file():
            raise InvalidInput(option, name, f"is not a notebook in {root}")
    paths = [root / name for name in names] or sorted(root.glob(pattern))
    if not paths:
        raise InvalidInput("--notebooks", str(root), f"holds no notebook ({pattern})")
    import nbformat

    for path in paths:
        try:
            nbformat.read(path, as_version=4)
        except Exception as exc:  # any reason a file is no notebook: bad input, before any work
            raise InvalidInput(
                option, path.name, f"is not a readable notebook ({type(exc).__name__})"
            ) from None
    return paths


def _cmd_html(args) -> int:
    from ccbook.teaching._export import export_html

    paths = _notebooks(args.notebooks, args.only, "NOTEBOOK")
    out = out_dir(args.out)
    report = export_html(paths, out)
    failed = [name for name, row in report.items() if row["error"]]
    if args.json:
        emit({"index": str(out / "index.html"), "notebooks": report})
        return EXIT_FAILED if failed else EXIT_OK
    for row in report.values():
        print(
            f"{out / row['html']}  ({row['seconds']} s{', FAILED: ' + row['error'] if row['error'] else ''})"
        )
    print(out / "index.html")
    return EXIT_FAILED if failed else EXIT_OK


def _cmd_course(args) -> int:
    from ccbook.teaching._course import build_course, grade

    if args.action == "build":
        paths = _notebooks(args.notebooks, args.only, "--only", "[0-9][0-9]_*.ipynb")
        released = build_course(paths, out_dir(args.course, "--course"))
        if args.json:
            emit({name: str(path) for name, path in released.items()})
            return EXIT_OK
        for name, path in released.items():
            print(f"{name}: student version {path}")
        return EXIT_OK
    if not args.submissions:
        raise InvalidInput("--submissions", None, "is required for `course grade`")
    rows = grade(Path(args.course), Path(args.submissions))
    if args.json:
        emit(rows)
        return EXIT_OK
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
    p.add_argument("--json", action="store_true", help="the result (or the error) as JSON")


def _add_html(sub) -> None:
    p = sub.add_parser("html", help="every notebook executed and exported to HTML, with an index page")
    p.add_argument("--out", required=True)
    p.add_argument("--notebooks", default=None, metavar="DIR")
    p.add_argument("only", nargs="*", metavar="NOTEBOOK", help="file names in that folder (default: all)")
    p.add_argument("--json", action="store_true", help="the report (or the error) as JSON")


#: command name → (add its sub-parser, its handler)
COMMANDS = {"course": (_add_course, _cmd_course), "html": (_add_html, _cmd_html)}
