"""The architecture is a rule: layer contracts (import-linter), lint and format (ruff), a module budget."""

import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(*cmd):
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)


def _tool(name):
    exe = Path(sys.executable).with_name(name)
    found = str(exe) if exe.exists() else shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed: pip install -r environment.txt")
    return found


def test_layer_contracts_hold():
    out = _run(_tool("lint-imports"))
    assert out.returncode == 0, out.stdout[-3000:]
    assert out.stdout.count("KEPT") >= 4


def test_ruff_lint_and_format_are_clean():
    lint = _run(_tool("ruff"), "check", "ccbook", "tests")
    assert lint.returncode == 0, lint.stdout[-3000:]
    fmt = _run(_tool("ruff"), "format", "--check", "ccbook", "tests")
    assert fmt.returncode == 0, fmt.stdout[-3000:]


#: The soft module budget, in lines of code (docstrings, comments and blank lines not counted: the
#: numpydoc documentation of a public class is not a reason to split it): a module past BUDGET is
#: named in a warning (time to look for a seam along an idea, not along a line count); past CEILING
#: it fails. Function size is ruff's job (C901, PLR0912, PLR0913, PLR0915, PLR0917 in pyproject.toml).
BUDGET, CEILING = 300, 500


def _code_lines(path) -> int:
    """Lines of ``path`` that hold code: not blank, not a comment, not inside a docstring."""
    import ast

    text = path.read_text()
    doc = set()
    for node in ast.walk(ast.parse(text)):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            value = body[0].value
            if isinstance(value, ast.Constant) and isinstance(value.value, str):
                doc.update(range(body[0].lineno, body[0].end_lineno + 1))
    lines = text.splitlines()
    return sum(
        1
        for i, line in enumerate(lines, 1)
        if line.strip() and not line.strip().startswith("#") and i not in doc
    )


def test_the_code_line_count_leaves_out_documentation(tmp_path):
    module = tmp_path / "m.py"
    module.write_text('"""Doc.\n\nMore."""\n\n# note\nx = 1\n\n\ndef f():\n    """F."""\n    return x\n')
    assert _code_lines(module) == 3


def test_modules_stay_within_the_budget():
    lengths = {str(p.relative_to(ROOT)): _code_lines(p) for p in (ROOT / "ccbook").rglob("*.py")}
    over = {name: n for name, n in sorted(lengths.items()) if n > BUDGET}
    too_long = {name: n for name, n in over.items() if n > CEILING}
    assert not too_long, (
        f"modules over {CEILING} lines of code (split along an idea): {too_long}; over {BUDGET}: {over}"
    )
    if over:
        warnings.warn(f"modules over the soft budget of {BUDGET} lines of code: {over}", stacklevel=1)


def test_readme_lists_every_public_name():
    import ccbook

    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Public imports") : text.index("## Repository layout")]
    missing = [name for name in ccbook.__all__ if f"`{name}`" not in section]
    assert not missing, f"README's Public imports lacks {missing}"


def _import_name(path: Path) -> str:
    """The module name pytest imports a test file under: its folders up to the first without __init__.py."""
    parts, folder = [path.stem], path.parent
    while (folder / "__init__.py").exists():
        parts.insert(0, folder.name)
        folder = folder.parent
    return ".".join(parts)


def test_tests_mirror_the_package():
    """tests/<pkg>/test_<name>.py sits beside the package it tests: every test folder is a ccbook package.

    A case folder's tests have the names of its modules (``tests/cases/pendulum/test_case.py``), so the
    folders with files of the same name are packages (``__init__.py``): pytest imports every test file
    under a name of its own.
    """
    files = list((ROOT / "tests").rglob("test_*.py"))
    folders = {p.parent.relative_to(ROOT / "tests") for p in files}
    strays = [
        str(f) for f in folders if f != Path(".") and not (ROOT / "ccbook" / f / "__init__.py").exists()
    ]
    assert not strays, f"test folders with no ccbook package of that name: {strays}"
    names = [_import_name(p) for p in files]
    twice = sorted({n for n in names if names.count(n) > 1})
    assert not twice, f"test files imported under the same name (add __init__.py to their folders): {twice}"
