"""The public face: the stub ``ccbook/__init__.pyi`` is the one list of public names, and it ships."""

import ast
import importlib
import inspect
import tomllib
import warnings
from pathlib import Path

import pytest

import ccbook
from tests.test_docstrings import public_callables, returns_value

ROOT = Path(__file__).resolve().parents[1]
STUB = ROOT / "ccbook" / "__init__.pyi"


def _stub_imports(path):
    """``{name: module}`` of every ``from .x import name`` of a stub, as ``lazy_loader`` reads it."""
    tree = ast.parse(path.read_text())
    found = {}
    for node in tree.body:
        if isinstance(node, ast.ImportFrom):
            assert node.level == 1, f"{path.name}: only relative imports, got {ast.unparse(node)}"
            for alias in node.names:
                assert alias.asname in (None, alias.name), f"{path.name}: renamed import {alias.name}"
                found[alias.name] = node.module
    return found


def _load(name):
    """Import a module; the third-party libraries it loads may add warning filters: keep them out."""
    with warnings.catch_warnings():
        return importlib.import_module(name)


def _stub_all(path):
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and [t.id for t in node.targets] == ["__all__"]:
            return ast.literal_eval(node.value)
    raise AssertionError(f"{path.name} has no __all__")


def test_the_stub_all_is_what_it_imports_and_what_ccbook_exposes():
    imported = _stub_imports(STUB)
    assert sorted(_stub_all(STUB)) == sorted(imported)
    assert ccbook.__all__ == sorted(imported)
    assert dir(ccbook) == ccbook.__all__


@pytest.mark.parametrize("name", sorted(_stub_imports(STUB)))
def test_every_stub_name_is_the_object_of_its_module(name):
    module = _stub_imports(STUB)[name]
    source = _load(f"ccbook.{module}")
    with warnings.catch_warnings():
        public = getattr(ccbook, name)
    assert public is getattr(source, name), f"{name} from ccbook.{module}"


def test_plotting_is_the_views_module():
    with warnings.catch_warnings():
        assert ccbook.plotting is _load("ccbook.views.plotting")


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="nope"):
        ccbook.nope  # noqa: B018


def test_the_stubs_ship_with_the_package():
    """Every ``*.pyi`` under ccbook/ matches a package-data pattern, so wheels carry the stubs."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["ccbook"]
    shipped = {p for pattern in patterns for p in (ROOT / "ccbook").glob(pattern)}
    stubs = set((ROOT / "ccbook").rglob("*.pyi"))
    assert STUB in stubs
    assert stubs <= shipped, f"stubs not in package-data: {sorted(map(str, stubs - shipped))}"
    assert "lazy_loader" in " ".join(config["project"]["dependencies"])


ALIASES = {
    "IsmDesign": "Theorem1Problem",
    "Theorem4Design": "Theorem4Problem",
    "SaturationDesign": "SaturationProblem",
    "Lemma7Design": "Lemma7Problem",
    "Lemma9Design": "Lemma9Problem",
    "Lemma11Design": "Lemma11Problem",
    "IntervalFeedbackDesign": "IntervalFeedbackProblem",
    "CertifiedIntervalDesign": "CertifiedIntervalProblem",
}


@pytest.mark.parametrize(("old", "new"), sorted(ALIASES.items()))
def test_the_old_designer_names_are_aliases_for_one_release(old, new):
    """The designers are named as problems (their ``solve`` returns a ``Design``); old names still work."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        cls = getattr(ccbook, new)
        assert getattr(ccbook, old) is cls
    assert cls.__name__ == new
    assert f"``{old}``" in cls.__doc__ and "one release" in cls.__doc__
    assert inspect.signature(cls.solve).return_annotation in ("Design", ccbook.Design)


def _unannotated(fn):
    """The parameters of ``fn`` without an annotation (and ``return`` if a value-returning one lacks it)."""
    sig = inspect.signature(fn)
    missing = [
        p.name for p in sig.parameters.values() if p.name not in ("self", "cls") and p.annotation is p.empty
    ]
    if sig.return_annotation is sig.empty and returns_value(fn) and not inspect.isclass(fn):
        missing.append("return")
    return missing


def test_py_typed_only_when_every_public_signature_is_annotated():
    """PEP 561's marker promises annotations: it may ship only when every public signature has them."""
    missing = {qual: m for qual, fn, _, _ in public_callables() if (m := _unannotated(fn))}
    assert missing, "every public signature is annotated: add ccbook/py.typed (and to package-data)"
    assert not (ROOT / "ccbook" / "py.typed").exists(), f"py.typed, but {len(missing)} callables lack types"
