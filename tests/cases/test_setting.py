"""A parsed setting: read-only, remembers its case, passes through its case's parse unchanged."""

import json
import pickle

import pytest

from ccbook import from_matrices
from ccbook.cases import get_case
from ccbook.cases._setting import Setting
from ccbook.errors import InvalidInput, plain


@pytest.fixture(scope="module")
def case():
    return get_case("saturation-demo")


def test_a_setting_is_a_read_only_mapping_of_every_value(case):
    s = case.parse({"u_max": "1.5"})
    assert isinstance(s, Setting) and s.case == "saturation-demo" and s.params is case.params
    assert dict(s) == {**case.defaults(), "u_max": 1.5} and s == dict(s) and len(s) == len(case.params)
    with pytest.raises(TypeError):
        s["u_max"] = 2.0  # type: ignore[index]
    with pytest.raises(AttributeError, match="read-only"):
        s.case = "pendulum"
    assert repr(s).startswith("Setting('saturation-demo', {") and json.loads(json.dumps(plain(s))) == plain(s)


def test_parse_returns_a_setting_of_its_case_unchanged_and_reads_a_copy_again(case):
    s = case.parse({"u_max": 1.2})
    assert case.parse(s) is s and get_case("saturation-demo").parse(s) is s  # same declarations
    changed = case.parse(dict(s, u_max=0.9))
    assert changed is not s and changed["u_max"] == 0.9 and changed["x0"] == s["x0"]
    with pytest.raises(InvalidInput) as info:
        case.parse(dict(s, x0=(5.0, 0.0)))  # a raw mapping is validated again
    assert info.value.argument == "x0"


def test_a_setting_of_other_declarations_is_read_again(monkeypatch):
    one = from_matrices("saturation", A=[[0, 1], [0, 0]], B=[[0], [1]], box=[2, 2], u_max=1, name="mine")
    two = from_matrices("saturation", A=[[0, 1], [0, 0]], B=[[0], [1]], box=[1, 1], u_max=1, name="mine")
    s = one.parse({"x0": (0.9, 0.0)})
    seen = []
    monkeypatch.setattr(two, "validate", seen.append)
    read = two.parse(s)  # the same name, other declarations: its values are read and checked again
    assert not s.of(two) and read.of(two) and read is not s and read == s and seen == [dict(s)]
    back = pickle.loads(pickle.dumps(s))  # a copy from another process is read again, too
    assert back == s and back.case == "mine" and not back.of(one) and one.parse(back) == s
