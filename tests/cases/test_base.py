"""Case parameters: parsing, validation, and the registry."""

import pytest

from ccbook.cases import Param, case_names, get_case
from ccbook.errors import InvalidInput


def test_registry_and_fresh_instances():
    assert "saturation-demo" in case_names()
    a, b = get_case("saturation-demo"), get_case("saturation-demo")
    assert a is not b
    with pytest.raises(InvalidInput, match="known cases"):
        get_case("pendulum-typo")


@pytest.mark.parametrize(
    "overrides, key",
    [
        ({"u_max": "abc"}, "u_max"),
        ({"u_max": "0"}, "u_max"),
        ({"u_max": "nan"}, "u_max"),
        ({"x0": "1,2,3"}, "x0"),
        ({"x0": "3,0"}, "x0"),
        ({"n_boundary": "2.5"}, "n_boundary"),
        ({"bogus": "1"}, "key"),
    ],
)
def test_bad_parameters_name_the_key(overrides, key):
    with pytest.raises(InvalidInput) as info:
        get_case("saturation-demo").parse(overrides)
    assert info.value.argument == key


def test_parse_converts_text():
    p = get_case("saturation-demo").parse({"u_max": "1.5", "x0": "0.2, -0.1", "n_boundary": "4"})
    assert p["u_max"] == 1.5 and p["x0"] == (0.2, -0.1) and p["n_boundary"] == 4


def test_param_kinds():
    assert Param("a", 1.0, "").kind == "float"
    assert Param("a", (1.0,), "").kind == "vector"
    assert Param("a", "x", "", choices=("x", "y")).convert("y") == "y"
    assert Param("a", 0.0, "", low=0.0, closed=True).convert("0") == 0.0
    with pytest.raises(InvalidInput):
        Param("a", "x", "", choices=("x", "y")).convert("z")
