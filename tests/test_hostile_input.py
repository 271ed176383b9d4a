"""Hostile input: every parameter of every case, through Case.parse, the CLI in-process and the API.

The strategies are built from each case's own ``params``, so a new case or parameter is covered
without editing this file. Every call must end with exit status 0, 2, 3 or 4 (or the matching ccbook
error), never a traceback, with strict JSON where asked. Work is bounded by lowering the documented
limits of :mod:`ccbook.limits` (a run above them is refused before it starts), not by timing.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ccbook.limits as limits
from ccbook.cases import CASES, case_names, get_case
from ccbook.cli import main
from ccbook.errors import CcbookError, InfeasibleDesign, InvalidInput

KINDS = {0: None, 2: "bad_input", 3: "infeasible", 4: "not_certified"}
NASTY_TEXT = [
    "",
    " ",
    "nan",
    "inf",
    "-inf",
    "1_0",
    "１",
    "٣",
    "0x10",
    "1e",
    "--1",
    "1,2,3",
    "true",
    "é",
    "1e999",
]
EXTREMES = [0.0, -0.0, -1.0, 1e-300, 1e-12, 1e-6, 1e6, 1e7, 1e308, -1e308, 5e-324]


@pytest.fixture
def small_limits(monkeypatch):
    """Limits low enough that any request the strategies can make finishes quickly."""
    monkeypatch.setattr(limits, "MAX_STEPS", 20_000)
    monkeypatch.setattr(limits, "MAX_SAMPLES", 300)
    monkeypatch.setattr(limits, "MAX_BISECTION", 10)
    monkeypatch.setattr(limits, "MAX_ALGORITHM_STEPS", 10)


def _number(p):
    """Numbers around the parameter's range, its edges and extremes."""
    lo = p.low if p.low is not None else (p.slider[0] if p.slider else -10.0)
    hi = p.high if p.high is not None else (p.slider[1] if p.slider else max(10.0, 4 * abs(lo)))
    inside = st.floats(min_value=float(lo), max_value=float(hi), allow_nan=False)
    edges = st.sampled_from([v for v in (p.low, p.high) if v is not None] + EXTREMES)
    weird = st.sampled_from([math.nan, math.inf, -math.inf])
    return st.one_of(inside, edges, weird)


def _text(value) -> str:
    if isinstance(value, tuple | list):
        return ",".join(_text(v) for v in value)
    return repr(value) if isinstance(value, float) else str(value)


def raw_values(p):
    """A hostile value for parameter ``p``: valid, out of range, wrong type, wrong length, odd text."""
    nasty = st.one_of(st.sampled_from(NASTY_TEXT), st.text(max_size=6))
    if p.kind == "choice":
        return st.one_of(st.sampled_from(p.choices), nasty, st.integers(-2, 2))
    if p.kind == "bool":
        return st.one_of(st.booleans(), st.sampled_from(["true", "0", "yes", "2"]), nasty)
    if p.kind == "vector":
        n = len(p.default)
        wrong = st.integers(0, n + 2).filter(lambda k: k != n)
        vec = st.tuples(*[_number(p)] * n)
        return st.one_of(
            vec, vec.map(_text), wrong.flatmap(lambda k: st.lists(_number(p), min_size=k, max_size=k)), nasty
        )
    if p.kind == "int":
        return st.one_of(st.integers(-5, 100), _number(p), _number(p).map(_text), nasty)
    return st.one_of(_number(p), _number(p).map(_text), nasty, st.booleans())


def settings_of(case, max_keys=2):
    """A mapping of up to ``max_keys`` hostile overrides of ``case``'s parameters."""
    keys = st.lists(
        st.sampled_from([p.name for p in case.params]), min_size=1, max_size=max_keys, unique=True
    )
    return keys.flatmap(lambda ks: st.fixed_dictionaries({k: raw_values(case.param(k)) for k in ks}))


def _strict_json(text: str):
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def _cli(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code in KINDS, (argv, code, err)
    assert "Traceback" not in err and "Traceback" not in out
    if "--json" in argv:
        record = _strict_json(out)
        if code == 4 and "kind" not in record:
            assert record["certified"] is False  # solved, not certified: the design record itself
        elif code:
            assert record["kind"] == KINDS[code], record
            assert {"key", "value", "allowed", "hint"} <= set(record)
    if code in (2, 3):
        assert err.count("\n") == 1, err  # an error is one line on stderr
    return code


@pytest.mark.parametrize("name", case_names())
@settings(max_examples=80, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_parse_accepts_or_names_the_key(name, data):
    case = get_case(name)
    raw = data.draw(settings_of(case, max_keys=3))
    try:
        params = case.parse(raw)
    except InvalidInput as exc:
        names = {p.name for p in case.params}
        assert set(exc.argument.split("/")) <= names, exc  # a key, or the keys of a ratio (t_final/dt)
        assert str(exc).startswith(exc.argument)
        return
    assert case.parse(params) == params  # a parsed setting parses to itself
    for key in raw:
        value = params[key]
        if case.param(key).kind in ("float", "vector"):
            assert all(math.isfinite(v) and abs(v) <= limits.MAX_MAGNITUDE for v in np.atleast_1d(value))


def _argv(command, name, raw):
    argv = [command, name, "--json"]
    for key, value in raw.items():
        argv += ["--set", f"{key}={_text(value)}"]
    return argv


@pytest.mark.parametrize("name", case_names())
@settings(max_examples=6, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_cli_design_ends_with_a_known_status(name, data, capsys, small_limits):
    raw = data.draw(settings_of(get_case(name), max_keys=1))
    _cli(capsys, _argv("design", name, raw))


@pytest.mark.parametrize("name", case_names())
@settings(max_examples=4, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_cli_simulate_ends_with_a_known_status(name, data, capsys, small_limits):
    case = get_case(name)
    raw = data.draw(settings_of(case, max_keys=1))
    argv = _argv("simulate", name, raw)
    if "t_final" not in raw:
        argv += ["--set", "t_final=0.2"]
    controller = data.draw(st.sampled_from([None, *CASES[name].controllers, "bogus"]))
    if controller is not None:
        argv += ["--controller", controller]
    _cli(capsys, argv)


@settings(max_examples=25)
@given(
    command=st.sampled_from(["design", "simulate", "figures", "bench", "cases", "nonsense"]),
    words=st.lists(
        st.sampled_from(["--set", "--json", "--out", "--runs", "--solver", "x=1", "", "-3", "pendulum"])
    ),
)
def test_cli_garbage_never_tracebacks(command, words):
    argv = [command, *words]
    if command in ("figures", "bench") and "--json" not in argv:
        argv.append("--json")  # hostile figures/bench calls must fail before any work
    if command == "figures":
        argv = ["figures", "99", *words]
    if command == "bench":
        argv = ["bench", "no-such-case", *words]
    code = main(argv)
    assert code in (0, 2)


MATRICES = st.one_of(
    st.lists(
        st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=0, max_size=3), max_size=3
    ),
    st.sampled_from(
        [[], [[]], [[1.0, 2.0], [3.0]], [[1 + 1j, 0], [0, 1]], "I", None, 3.0, [[1e308, 0], [0, 1e308]]]
    ),
    st.builds(lambda s: s * np.eye(2), st.sampled_from([1e-320, 1e-200, -1.0, 0.0, 1.0, 1e150, np.nan])),
)


def _constructors():
    from ccbook.core.sets import Ellipsoid, Polytope
    from ccbook.methods.saturation import SaturationProblem
    from ccbook.sim.controllers import Linear, SaturatedLinear
    from ccbook.sim.disturbances import Constant, WorstCase
    from ccbook.sim.plants import LinearPlant

    A = [[0.0, 1.0], [1.0, 0.0]]
    return {
        "Ellipsoid": lambda M: Ellipsoid(M),
        "Ellipsoid.boundary": lambda M: Ellipsoid(np.eye(2)).boundary(M),
        "Polytope": lambda M: Polytope(M),
        "Polytope.box": lambda M: Polytope.box(M),
        "LinearPlant.A": lambda M: LinearPlant(M, [[0.0], [1.0]]),
        "LinearPlant.B": lambda M: LinearPlant(A, M),
        "SaturationProblem.B": lambda M: SaturationProblem(A, M),
        "SaturationProblem.u_max": lambda M: SaturationProblem(A, [[0.0], [1.0]], through_x0=False).solve(M),
        "Linear": lambda M: Linear(M),
        "SaturatedLinear": lambda M: SaturatedLinear([[1.0, 0.0]], M),
        "Constant": lambda M: Constant(M),
        "WorstCase": lambda M: WorstCase(M, 1.0),
    }


@pytest.mark.parametrize("name", sorted(_constructors()))
@settings(max_examples=25)
@given(value=MATRICES)
def test_public_constructors_accept_or_raise_a_ccbook_error(name, value):
    try:
        _constructors()[name](value)
    except InvalidInput as exc:
        assert exc.argument and str(exc).startswith(exc.argument)
    except InfeasibleDesign:
        pass


def test_every_error_kind_has_an_exit_status():
    for exc in (InvalidInput("k", 1, "must be 2"), InfeasibleDesign("case", "no")):
        assert exc.kind in KINDS.values()
        assert isinstance(exc, CcbookError)
        assert _strict_json(json.dumps(exc.to_dict()))["kind"] == exc.kind
