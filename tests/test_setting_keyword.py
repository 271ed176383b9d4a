"""One name for a mapping of values: ``setting=``; ``params=`` is its old name, kept for one release.

``params`` names the declarations (``Case.params``) and the reports' JSON key; a keyword that takes
values is ``setting``. The old keyword still works, with a ``DeprecationWarning`` naming the new one,
and giving both is an ``InvalidInput``.
"""

import importlib
import inspect
import pkgutil

import pytest

import ccbook
import ccbook.teaching.exercises as exercises
from ccbook import falsify, sweep
from ccbook._validation import setting_keyword
from ccbook.errors import InvalidInput
from ccbook.teaching.exercises import ch02

SHORT = {"t_final": 0.5}


class _Inline:
    """An executor that runs each task at once, in this process."""

    def submit(self, fn, *args):
        from concurrent.futures import Future

        future = Future()
        future.set_result(fn(*args))
        return future

    def shutdown(self, wait=True):
        pass


def test_falsify_takes_setting_and_params_is_its_deprecated_alias():
    new = falsify("saturation-demo", 2, setting=SHORT)
    assert new["params"]["t_final"] == 0.5  # the report's key stays params (the JSON contract)
    with pytest.warns(DeprecationWarning, match=r"falsify\(params=\.\.\.\) is deprecated: use setting="):
        old = falsify("saturation-demo", 2, params=SHORT)
    assert old["params"] == new["params"] and old["violations"] == new["violations"]


def test_falsify_refuses_both_keywords_before_any_run(monkeypatch):
    import ccbook.studies.falsification._harness as harness

    monkeypatch.setattr(harness, "integrate", lambda *a, **k: pytest.fail("runs started"))
    with pytest.raises(InvalidInput, match="give setting only") as info:
        falsify("saturation-demo", 2, setting=SHORT, params=SHORT)
    assert info.value.argument == "params"


def test_sweep_takes_setting_and_params_is_its_deprecated_alias():
    grid, values = (("u_max", [1.0]), ("t_final", [5.0])), {"x0": (0.25, 0.0)}
    new = sweep("saturation-demo", *grid, setting=values, executor=_Inline())
    assert new.params["x0"] == (0.25, 0.0)
    with pytest.warns(DeprecationWarning, match="use setting="):
        old = sweep("saturation-demo", *grid, params=values, executor=_Inline())
    assert old.params == new.params and old.feasible.tolist() == new.feasible.tolist()
    with pytest.raises(InvalidInput, match="give setting only"):
        sweep("saturation-demo", *grid, setting={}, params={}, executor=_Inline())


def test_an_exercise_checker_reads_its_setting_under_either_name():
    with pytest.raises(InvalidInput) as info:
        ch02.smallest_u_max(0.5, setting={"u_max": "abc"})  # the setting is read, and checked
    assert info.value.argument == "u_max"
    warns = pytest.warns(DeprecationWarning, match=r"smallest_u_max\(params=\.\.\.\)")
    with warns, pytest.raises(InvalidInput):
        ch02.smallest_u_max(0.5, params={"u_max": "abc"})
    with pytest.raises(InvalidInput, match="give setting only"):
        ch02.smallest_u_max(0.5, setting={}, params={})


def test_the_alias_keeps_the_signature_tools_read():
    @setting_keyword
    def f(*, setting=None):
        """f."""
        return setting

    assert list(inspect.signature(f).parameters) == ["setting"] and f.__name__ == "f"
    assert f() is None and f(setting=1) == 1


def _public_functions():
    """``(qualified name, function)`` of ccbook's public functions and the exercise checkers."""
    for name in ccbook.__all__:
        obj = getattr(ccbook, name)
        if inspect.isfunction(obj):
            yield name, obj
    for info in pkgutil.iter_modules(exercises.__path__):
        module = importlib.import_module(f"{exercises.__name__}.{info.name}")
        for name in getattr(module, "__all__", ()):
            if inspect.isfunction(obj := getattr(module, name)):
                yield f"{info.name}.{name}", obj


def test_no_public_function_takes_a_params_keyword_and_each_setting_keyword_has_the_alias():
    functions = dict(_public_functions())
    assert {"falsify", "sweep", "ch02.smallest_u_max", "ch08.largest_h_min"} <= functions.keys()
    takes_params = [name for name, fn in functions.items() if "params" in inspect.signature(fn).parameters]
    assert takes_params == []
    keyword_only = [
        name
        for name, fn in functions.items()
        if (p := inspect.signature(fn).parameters.get("setting")) is not None and p.kind == p.KEYWORD_ONLY
    ]
    assert [name for name in keyword_only if not hasattr(functions[name], "__wrapped__")] == []
