"""Course use: build an nbgrader course folder from the notebooks, autograde submissions, write scores.

The chapter notebooks are nbgrader *source* notebooks: each exercise has an answer cell (nbgrader
``solution``, the instructor's solution between ``### BEGIN SOLUTION`` and ``### END SOLUTION``) and a
check cell (nbgrader ``grade`` with points, locked) that calls a checker of :mod:`ccbook.teaching.exercises`.

- :func:`build_course` copies the chosen notebooks into ``COURSE/source/<assignment>/``, writes
  ``nbgrader_config.py`` and runs ``nbgrader generate_assignment``: ``COURSE/release/`` then holds the
  student versions, without solutions.
- :func:`grade` copies ``SUBMISSIONS/<student>/<notebook>.ipynb`` into ``COURSE/submitted/``, runs
  ``nbgrader autograde`` and ``nbgrader export`` and returns the score table (also written as
  ``COURSE/scores.md`` and ``COURSE/grades.csv``).

nbgrader runs as a program of the same environment; it calls ``alembic`` from PATH, so the
environment's ``bin`` folder is put first on PATH for it.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

from ccbook.errors import CcbookError, InvalidInput

__all__ = ["assignment_name", "build_course", "grade", "NBGRADER_TIMEOUT"]

#: seconds one nbgrader call may take (a whole class's autograding of one notebook included)
NBGRADER_TIMEOUT = 1800

_CONFIG = """c = get_config()
c.CourseDirectory.course_id = "ccbook"
c.CourseDirectory.root = {root!r}
# the student's answer cell keeps its `answer = None` line and gets this comment instead of the solution
c.ClearSolutions.code_stub = {{"python": "# YOUR CODE HERE"}}
c.ExecutePreprocessor.timeout = 300
"""


def assignment_name(notebook: Path) -> str:
    """The assignment a notebook becomes: its file name without suffix (``03_ism_linear``)."""
    return Path(notebook).stem


def _nbgrader(course: Path, *args: str) -> str:
    exe = Path(sys.executable).parent
    env = dict(os.environ, PATH=f"{exe}{os.pathsep}{os.environ.get('PATH', '')}")
    package_root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = package_root + os.pathsep + env.get("PYTHONPATH", "")
    cmd = [sys.executable, "-m", "nbgrader", *args]
    try:
        done = subprocess.run(
            cmd, cwd=course, env=env, capture_output=True, text=True, timeout=NBGRADER_TIMEOUT
        )
    except subprocess.TimeoutExpired:
        raise CcbookError(f"nbgrader {args[0]} took longer than {NBGRADER_TIMEOUT} s") from None
    if done.returncode != 0:
        tail = (done.stderr or done.stdout).strip().splitlines()[-3:]
        raise CcbookError(f"nbgrader {args[0]} failed: " + " | ".join(tail))
    return done.stdout + done.stderr


def build_course(notebooks: list[Path], course: Path) -> dict[str, Path]:
    """Make the instructor's course folder and the student versions of ``notebooks``.

    Parameters
    ----------
    notebooks : list of Path
        Source notebooks (with solutions), e.g. ``notebooks/02_preliminaries.ipynb``.
    course : Path
        The course folder; created if missing.

    Returns
    -------
    dict of str → Path
        Assignment name → the student version in ``course/release``.
    """
    if not notebooks:
        raise InvalidInput("notebooks", notebooks, "needs at least one notebook")
    course.mkdir(parents=True, exist_ok=True)
    (course / "nbgrader_config.py").write_text(_CONFIG.format(root=str(course.resolve())))
    released = {}
    for path in notebooks:
        name = assignment_name(path)
        target = course / "source" / name
        target.mkdir(parents=True, exist_ok=True)
        shutil.copy2(path, target / path.name)
        _nbgrader(course, "generate_assignment", name, "--force")
        released[name] = course / "release" / name / path.name
    return released


def grade(course: Path, submissions: Path) -> list[dict[str, object]]:
    """Autograde ``submissions/<student>/<notebook>.ipynb`` and return one score row per submission.

    Returns
    -------
    list of dict
        ``student``, ``assignment``, ``score``, ``max_score``, sorted by assignment and student.
    """
    if not (course / "nbgrader_config.py").is_file() or not (course / "source").is_dir():
        raise InvalidInput(
            "course", str(course), "is not a course folder with its sources (run `course build` first)"
        )
    if not submissions.is_dir():
        raise InvalidInput("submissions", str(submissions), "is not a folder of <student>/<notebook>.ipynb")
    assignments = {p.name for p in (course / "source").iterdir() if p.is_dir()}
    graded = set()
    for student in sorted(p for p in submissions.iterdir() if p.is_dir()):
        for nb in sorted(student.glob("*.ipynb")):
            name = assignment_name(nb)
            if name not in assignments:
                raise InvalidInput("submission", str(nb), "is not one of the course's assignments")
            target = course / "submitted" / student.name / name
            target.mkdir(parents=True, exist_ok=True)
            shutil.copy2(nb, target / nb.name)
            graded.add(name)
    if not graded:
        raise InvalidInput("submissions", str(submissions), "holds no <student>/<notebook>.ipynb")
    for name in sorted(graded):
        _nbgrader(course, "autograde", name, "--create", "--force")
    _nbgrader(course, "export", "--to", str(course / "grades.csv"))
    with (course / "grades.csv").open() as fh:
        rows = [
            {
                "student": r["student_id"],
                "assignment": r["assignment"],
                "score": float(r["score"]),
                "max_score": float(r["max_score"]),
            }
            for r in csv.DictReader(fh)
        ]
    rows.sort(key=lambda r: (r["assignment"], r["student"]))
    lines = ["| assignment | student | score | of |", "|---|---|---|---|"]
    lines += [f"| {r['assignment']} | {r['student']} | {r['score']:g} | {r['max_score']:g} |" for r in rows]
    (course / "scores.md").write_text("\n".join(lines) + "\n")
    return rows
