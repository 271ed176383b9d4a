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


#: The soft module budget: a module past BUDGET lines is named in a warning (time to look for a seam
#: along an idea, not along a line count); past CEILING it fails. Function size is ruff's job
#: (C901, PLR0912, PLR0913, PLR0915, PLR0917 in pyproject.toml).
BUDGET, CEILING = 300, 500


def test_modules_stay_within_the_budget():
    lengths = {
        str(p.relative_to(ROOT)): len(p.read_text().splitlines()) for p in (ROOT / "ccbook").rglob("*.py")
    }
    over = {name: n for name, n in sorted(lengths.items()) if n > BUDGET}
    too_long = {name: n for name, n in over.items() if n > CEILING}
    assert not too_long, (
        f"modules over {CEILING} lines (split along an idea): {too_long}; over {BUDGET}: {over}"
    )
    if over:
        warnings.warn(f"modules over the soft budget of {BUDGET} lines: {over}", stacklevel=1)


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
