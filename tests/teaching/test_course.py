"""Course use end to end: nbgrader builds the student version, autogrades a right and a wrong submission."""

import shutil
from pathlib import Path

import nbformat
import pytest

from ccbook.cli import main

pytest.importorskip("nbgrader", reason="needs the course extra: pip install -e .[course]")
NOTEBOOK = Path(__file__).resolve().parents[2] / "notebooks" / "02_preliminaries.ipynb"


def _answer(cell, solution: bool) -> str:
    """The student's answer cell filled with the instructor's solution, or with wrong values."""
    if solution:
        return cell.source.replace("### BEGIN SOLUTION\n", "").replace("### END SOLUTION", "")
    return cell.source.split("### BEGIN SOLUTION")[0] + "answer_1, answer_3, answer_4 = 2.5, (0.5, 0.2), 1.0"


def test_build_release_and_autograde(tmp_path):
    course = tmp_path / "course"
    assert main(["course", "build", "--course", str(course), "--only", NOTEBOOK.name]) == 0
    release = nbformat.read(course / "release" / NOTEBOOK.stem / NOTEBOOK.name, as_version=4)
    source = {c.id: c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    answers = [c for c in release.cells if c.id.endswith("-answer")]
    assert len(answers) >= 2
    for cell in answers:
        assert "BEGIN SOLUTION" not in cell.source and "YOUR CODE HERE" in cell.source
    checks = [c for c in release.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert checks and all(c.source == source[c.id].source for c in checks)
    subs = tmp_path / "subs"
    for student, right in (("right", True), ("wrong", False)):
        nb = nbformat.read(course / "release" / NOTEBOOK.stem / NOTEBOOK.name, as_version=4)
        for cell in nb.cells:
            if cell.id.endswith("-answer"):
                cell.source = (
                    _answer(source[cell.id], right) if right or cell.id == "ex2-1-answer" else cell.source
                )
        (subs / student).mkdir(parents=True)
        nbformat.write(nb, subs / student / NOTEBOOK.name)
    assert main(["course", "grade", "--course", str(course), "--submissions", str(subs)]) == 0
    scores = {
        line.split("|")[2].strip(): line for line in (course / "scores.md").read_text().splitlines()[2:]
    }
    total = sum(c.metadata["nbgrader"]["points"] for c in checks)
    right, wrong = (float(scores[s].split("|")[3]) for s in ("right", "wrong"))
    assert right == total
    assert wrong < total
    shutil.rmtree(course)


def test_course_bad_input(tmp_path):
    assert main(["course", "grade", "--course", str(tmp_path), "--submissions", str(tmp_path)]) == 2
    assert main(["course", "build", "--course", str(tmp_path / "c"), "--only", "nope.ipynb"]) == 2
    assert main(["course", "grade", "--course", str(tmp_path)]) == 2
