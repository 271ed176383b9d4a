"""Every import and every ``ccbook.`` name the README shows works."""

import ast
import importlib
import re
import warnings
from pathlib import Path

import pytest

import ccbook

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()

FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.MULTILINE | re.DOTALL)
SPAN = re.compile(r"`((?:[^`\n]|\n(?!\n))+)`")  # a code span may wrap a line, not a paragraph
DOTTED = re.compile(r"(?<![\w/-])ccbook(?:\.\w+)+")


def _line(offset, text=README):
    return text.count("\n", 0, offset) + 1


def _python_lines(code):
    """The Python statements of a code block: a doctest's ``>>>``/``...`` lines, or the block itself."""
    if ">>>" not in code:
        return [code]
    return [line.strip()[4:] for line in code.splitlines() if line.strip().startswith((">>>", "..."))]


def _snippets():
    """``(line, code)`` of every Python block and every inline code span of the README."""
    found = []
    for fence in FENCE.finditer(README):
        if fence.group(1) in ("python", "py", "pycon", "ipython"):
            found += [(_line(fence.start(2)), code) for code in _python_lines(fence.group(2))]
    prose = FENCE.sub(lambda m: "\n" * m.group(0).count("\n"), README)
    found += [(_line(span.start(), prose), " ".join(span.group(1).split())) for span in SPAN.finditer(prose)]
    return found


def _imports():
    """``(line, statement)`` of every ``import ccbook...``/``from ccbook... import ...`` the README shows."""
    found = []
    for line, code in _snippets():
        try:
            tree = ast.parse(code)
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "ccbook":
                found.append((line, ast.unparse(node)))
            elif isinstance(node, ast.Import) and any(a.name.split(".")[0] == "ccbook" for a in node.names):
                found.append((line, ast.unparse(node)))
    return found


def _dotted_names():
    """``(line, name)`` of every dotted ``ccbook.x.y`` name in the README's code (not ``python -m``)."""
    found = {}
    for line, code in _snippets():
        for match in DOTTED.finditer(code):
            found.setdefault(match.group(0), line)
    return sorted((line, name) for name, line in found.items())


def _resolve(dotted):
    """The object a dotted name names: the longest importable module prefix, then attributes."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attr in parts[cut:]:
            obj = getattr(obj, attr)
        return obj
    raise ModuleNotFoundError(dotted)


def test_the_readme_shows_imports_and_names():
    assert len(_imports()) >= 3
    assert len(_dotted_names()) >= 5


@pytest.mark.parametrize(("line", "statement"), _imports(), ids=[f"L{n}:{s}" for n, s in _imports()])
def test_every_readme_import_works(line, statement):
    with warnings.catch_warnings():
        try:
            exec(statement, {})
        except ImportError as error:
            pytest.fail(f"README.md line {line}: `{statement}` fails: {error}")


@pytest.mark.parametrize(("line", "name"), _dotted_names(), ids=[f"L{n}:{s}" for n, s in _dotted_names()])
def test_every_dotted_readme_name_exists(line, name):
    with warnings.catch_warnings():
        try:
            _resolve(name)
        except (ImportError, AttributeError) as error:
            pytest.fail(f"README.md line {line}: `{name}` does not resolve: {error}")


def test_the_public_imports_section_names_only_public_names():
    """The reverse of the architecture test: each name listed under "Public imports" is in ``__all__``."""
    section = README[README.index("## Public imports") : README.index("## Repository layout")]
    listed = {
        name for item in re.findall(r"^- \*\*.*$", section, re.MULTILINE) for name in SPAN.findall(item)
    }
    assert listed, "no names found under Public imports"
    unknown = sorted(listed - set(ccbook.__all__))
    assert not unknown, f"README lists names ccbook does not export: {unknown}"
