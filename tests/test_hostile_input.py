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
    from ccbook.methods._saturation import SaturationProblem
    from ccbook.sim._controllers import Linear, SaturatedLinear
    from ccbook.sim._disturbances import Constant, WorstCase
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


# Issue 18 §4 and issue 21: the commands and entry points added since, and errors that name the key set.
def _error(capsys, argv, key):
    """``argv`` exits 2 with one line naming ``key`` (and, with ``--json``, the error object)."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == 2, (argv, code, err)
    assert err.count("\n") == 1 and f"bad input: {key} = " in err and "Traceback" not in err, err
    if "--json" in argv:
        record = _strict_json(out)
        assert record["kind"] == "bad_input" and record["key"] == key, record


@pytest.mark.parametrize("name", case_names())
@pytest.mark.parametrize("factor", [1e-6, 0.1, 0.4])
def test_a_horizon_shorter_than_one_step_or_sample_is_refused(name, factor, capsys):
    case = get_case(name)
    defaults = case.defaults()
    t_final = factor * max(defaults[k] for k in ("dt", "h", "h_min") if k in defaults)
    _error(capsys, ["simulate", name, "--json", "--set", f"t_final={t_final!r}"], "t_final")
    with pytest.raises(InvalidInput) as info:
        case.parse({"t_final": t_final})
    assert info.value.argument == "t_final" and "at least" in info.value.problem


def test_a_horizon_of_one_step_or_sample_is_accepted():
    assert get_case("umr-et").parse({"t_final": 0.004, "h_min": 0.004})["t_final"] == 0.004
    assert get_case("pendulum").parse({"t_final": 1e-3})["t_final"] == 1e-3


@pytest.mark.parametrize(
    "name, raw, key, words",
    [
        ("omr", {"x_max": 1e-3}, "x_max", "ref_amp"),
        ("umr-lemniscate", {"omega0": 1e6}, "omega0", "v_max"),
        ("umr-lemniscate", {"x_wall": 1e-3}, "x_wall", "workspace"),
        ("umr-sine", {"y_wall": 1e-3}, "y_wall", "workspace"),
        ("umr-et", {"x_max": 0.5}, "x_max", "reference path"),  # not x_max/y_max: y_max is the default
        ("et-example", {"h_min": 20.0, "h_max": 30.0}, "h_min", "t_final"),  # the key the check speaks of
    ],
)
def test_an_error_names_the_parameter_the_reader_set(name, raw, key, words, capsys):
    with pytest.raises(InvalidInput) as info:
        get_case(name).parse(raw)
    assert info.value.argument == key and str(info.value).startswith(f"{key} = ")
    assert words in info.value.problem
    assert not any(inner in str(info.value) for inner in ("x_bounds", "y_bounds"))  # not parameters
    _error(capsys, _argv("design", name, raw), key)


def test_an_error_on_several_keys_names_those_the_reader_set():
    case = get_case("umr-et")
    with pytest.raises(InvalidInput) as info:
        case.parse({"x_max": 0.5, "y_max": 0.5})
    assert info.value.argument == "x_max/y_max" and info.value.value == (0.5, 0.5)
    with pytest.raises(InvalidInput) as info:
        case.parse({"dt": 1e-9})  # a ratio names both keys whichever was set
    assert info.value.argument == "t_final/dt"


@pytest.mark.parametrize(
    "name, raw, reason",
    [
        ("umr-lemniscate", {"kappa": 2.0}, "budget"),  # Theorem 4's data: x_bounds, u0max_printed, ...
        ("umr-sine", {"u0_share": (0.99, 0.99)}, "budget"),
        ("umr-et", {"x_max": 1.05}, "Lemma 7"),  # Lemma 7's data: u_max, w_max, delta, x0_ball
    ],
)
def test_a_missing_design_names_the_parameters_the_reader_set(name, raw, reason):
    with pytest.raises(InfeasibleDesign) as info:
        get_case(name).design(raw)
    assert info.value.params == raw and reason in str(info.value)
    shown = str(info.value).split("[")[1].split("]")[0]
    assert all(inner not in shown for inner in ("x_bounds", "y_bounds", "u0max_printed", "w_max", "delta"))
    plain = {k: list(v) if isinstance(v, tuple) else v for k, v in raw.items()}
    assert info.value.to_dict()["value"] == plain  # what --json shows


def test_a_missing_design_at_the_defaults_keeps_the_method_data():
    from ccbook.cases._setting import blame_infeasible

    case = get_case("umr-lemniscate")
    inner = InfeasibleDesign("umr", "a reason", {"x_bounds": (-1.0, 1.0)})
    assert blame_infeasible(inner, case, case.parse({})) is inner  # nothing changed: the data is all there is
    mine = InfeasibleDesign("umr", "a reason", {"kappa": 2.0})
    assert blame_infeasible(mine, case, case.parse({"kappa": 2.0})) is mine  # already the reader's names


@pytest.mark.parametrize("raw, key", [({"d_max": 1e-9}, "d_max"), ({"gamma3": 1e-9}, "gamma3")])
def test_a_data_check_inside_a_design_names_the_parameter_set(raw, key, capsys):
    _error(capsys, _argv("design", "umr-et", raw), key)


def test_a_check_that_names_the_changed_key_keeps_its_message():
    with pytest.raises(InvalidInput) as info:
        get_case("omr").parse({"ref_amp": 5.0})
    assert info.value.argument == "ref_amp" and "makes" not in info.value.problem


@pytest.mark.parametrize("name", ["saturation-demo", "pendulum", "omr", "umr-lemniscate", "umr-et"])
def test_scs_is_refused_for_a_design_before_any_solve(name, capsys, monkeypatch):
    from ccbook.lmi._program import LmiProgram

    monkeypatch.setattr(LmiProgram, "solve", lambda *a, **k: pytest.fail("a solve started"))
    _error(capsys, ["design", name, "--solver", "SCS", "--json"], "solver")
    with pytest.raises(InvalidInput) as info:
        get_case(name).design({}, solver="scs")
    assert "CLARABEL" in info.value.problem


def test_omr_ranges_keep_the_lmis_well_scaled():
    case = get_case("omr")
    for key in ("tau_max_xy", "tau_max_theta"):
        with pytest.raises(InvalidInput) as info:
            case.parse({key: 1e6})
        assert info.value.argument == key
    assert case.design({"ref_amp": 0.0}).certified  # r̄ = 0 has no (23d): designed at r̄ = 1e-9
    assert case.design({"tau_max_xy": 9e3}).certified


_GRID = ("sweep", "pendulum", "--x", "u_max=4:6:2", "--y", "w_bar=1:2:2")


@pytest.mark.parametrize(
    "extra, key",
    [
        (("--scheduler", "tcp://127.0.0.1:1"), "--scheduler"),  # nothing listens: refused at once
        (("--scheduler", "bogus"), "--scheduler"),
        (("--scheduler", "tcp://127.0.0.1"), "--scheduler"),
        (("--workers", "2", "--scheduler", "tcp://127.0.0.1:1"), "command line"),  # 2 is the default
        (("--out", "missing-folder/map.csv"), "--out"),
    ],
)
def test_sweep_refuses_bad_options_before_any_cell(extra, key, capsys, tmp_path, monkeypatch):
    import ccbook.studies._sweeps as sweeps

    monkeypatch.setattr(sweeps, "sweep", lambda *a, **k: pytest.fail("the sweep started"))
    monkeypatch.chdir(tmp_path)
    out = () if "--out" in extra else ("--out", str(tmp_path / "map.csv"))
    _error(capsys, [*_GRID, *extra, *out, "--json"], key)


AXES = [
    ("u_max", [4.0, 5.0], "extra"),
    None,
    ("u_max", []),
    ("u_max", "abc"),
    ("u_max", [4.0, -1.0, 5.0]),  # a bad value inside the axis, not at its ends
    ("no_such_key", [1.0]),
    (3, [1.0]),
    "u_max=1:2",
]


@pytest.mark.parametrize("axis", AXES, ids=repr)
def test_sweep_api_axes_are_checked_before_any_cell(axis, monkeypatch):
    import ccbook.studies._sweeps as sweeps

    monkeypatch.setattr(sweeps, "ProcessPoolExecutor", lambda *a, **k: pytest.fail("cells started"))
    with pytest.raises(InvalidInput) as info:
        sweeps.sweep("pendulum", axis, ("w_bar", [1.0]))
    assert info.value.argument in ("x", "x values", "key", "u_max")


def test_sweep_api_reads_an_axis_given_as_text(monkeypatch):
    import ccbook.studies._sweeps as sweeps

    result = sweeps.sweep("saturation-demo", "u_max=1:2:2", ("t_final", [5.0]), executor=_Inline())
    assert result.xs.tolist() == [1.0, 2.0] and result.feasible.shape == (1, 2)


class _Inline:
    """An executor that runs each task at once, in this process."""

    def submit(self, fn, *args):
        from concurrent.futures import Future

        future = Future()
        future.set_result(fn(*args))
        return future


@pytest.mark.parametrize("name", ["../README.md", "/etc/passwd", "x.ipynb", "sub/x.ipynb", ".."])
def test_html_and_course_take_notebook_names_in_the_folder_only(name, capsys, tmp_path):
    _error(capsys, ["html", "--out", str(tmp_path / "h"), name, "--json"], "NOTEBOOK")
    _error(capsys, ["course", "build", "--course", str(tmp_path / "c"), "--only", name, "--json"], "--only")
    assert not (tmp_path / "h").exists() and not (tmp_path / "c").exists()  # nothing was written


def test_notebooks_folder_and_files_are_checked(capsys, tmp_path):
    (tmp_path / "bad.ipynb").write_text("not json")
    html = ["html", "--out", str(tmp_path / "h"), "--notebooks"]
    _error(capsys, [*html, str(tmp_path)], "NOTEBOOK")
    _error(capsys, [*html, str(tmp_path / "nothing-here")], "--notebooks")
    (tmp_path / "empty").mkdir()
    _error(capsys, [*html, str(tmp_path / "empty")], "--notebooks")


def test_course_errors_name_the_option_set(capsys, tmp_path):
    _error(capsys, ["course", "build", "--course", "", "--only", "02_preliminaries.ipynb"], "--course")
    course = tmp_path / "course"  # a configuration but no sources
    course.mkdir()
    (course / "nbgrader_config.py").write_text("")
    (tmp_path / "subs" / "alice").mkdir(parents=True)
    grade = ["course", "grade", "--course", str(course), "--submissions", str(tmp_path / "subs")]
    _error(capsys, [*grade, "--json"], "course")


def test_bench_names_falsify_runs(capsys, monkeypatch):
    import ccbook.studies._bench as bench

    monkeypatch.setattr(bench, "bench_engine", lambda *a: pytest.fail("the bench started"))
    _error(capsys, ["bench", "--falsify-runs", "-1", "--json"], "--falsify-runs")


def _api_calls():
    from ccbook import from_matrices, simulate
    from ccbook.core.sets import Ellipsoid, Polytope
    from ccbook.sim.plants import LinearPlant
    from ccbook.studies.falsification import falsify

    E = Ellipsoid(np.eye(2))
    sat = {"A": [[0.0, 1.0], [0.0, -1.0]], "B": [[0.0], [1.0]], "box": [2.0, 2.0], "u_max": 1.0}
    pendulum = get_case("pendulum")

    def fm(**changes):
        return from_matrices("saturation", **{**sat, **changes})

    def fz(**options):
        return falsify(pendulum, 2, **options)

    return {
        "level('abc')": (lambda: E.level("abc"), "x"),
        "level(complex)": (lambda: E.level([1j, 0.0]), "x"),
        "project(['a'])": (lambda: E.project(["a"]), "coords"),
        "project([0.7])": (lambda: E.project([0.7]), "coords"),  # never truncated to index 0
        "project([True])": (lambda: E.project([True]), "coords"),
        "contains_ellipsoid(array)": (lambda: E.contains_ellipsoid(np.eye(2)), "other"),
        "Polytope.project([0.7])": (lambda: Polytope.box([1.0, 1.0]).project([0.7]), "coords"),
        "Polytope.contains_ellipsoid(array)": (
            lambda: Polytope.box([1.0, 1.0]).contains_ellipsoid(np.eye(2)),
            "ellipsoid",
        ),
        "scaled(inf)": (lambda: E.scaled(np.inf), "level"),
        "scaled(1e-320)": (lambda: E.scaled(1e-320), "level"),
        "scaled('abc')": (lambda: E.scaled("abc"), "level"),
        "get_case(['pendulum'])": (lambda: get_case(["pendulum"]), "case"),
        "simulate(controller=None)": (
            lambda: simulate(LinearPlant(np.eye(2), [[0.0], [1.0]]), None, [0.0, 0.0], t_final=1.0),
            "controller",
        ),
        "falsify(None)": (lambda: falsify(None, 2), "case"),
        "falsify(42)": (lambda: falsify(42, 2), "case"),
        "falsify(reference_share='0.5')": (lambda: fz(reference_share="0.5"), "reference_share"),
        "falsify(reference_share=None)": (lambda: fz(reference_share=None), "reference_share"),
        "falsify(reference_share=2)": (lambda: fz(reference_share=2.0), "reference_share"),
        "falsify(design='abc')": (lambda: fz(design="abc"), "design"),
        "from_matrices(B empty)": (lambda: fm(B=np.zeros((2, 0))), "B"),
        "from_matrices(box complex)": (lambda: fm(box=[2 + 1j, 2]), "box"),
        "from_matrices(u_max=True)": (lambda: fm(u_max=True), "u_max"),
        "from_matrices(name=42)": (lambda: fm(name=42), "name"),
        "from_matrices(rhs short)": (
            lambda: fm(rhs=lambda t, x, u, w: [0.0]),
            "rhs",
        ),
        "from_matrices(rhs raises)": (
            lambda: fm(rhs=lambda t, x, u, w: w[0]),
            "rhs",
        ),
        "from_matrices(x_bar with box)": (lambda: fm(x_bar=(1.0, 1.0)), "x_bar"),
        "from_matrices(method=[])": (lambda: from_matrices([], **sat), "method"),
    }


@pytest.mark.parametrize("label", sorted(_api_calls()))
def test_api_entry_points_refuse_bad_arguments_by_name(label):
    call, key = _api_calls()[label]
    with pytest.raises(InvalidInput) as info:
        call()
    assert info.value.argument == key and str(info.value).startswith(f"{key} = "), info.value


def test_falsify_takes_a_tiny_reference_share_and_another_cases_design_is_refused():
    from ccbook.studies.falsification import falsify

    report = falsify("saturation-demo", 2, setting={"t_final": 0.5}, reference_share=1e-300)
    assert report["reference"]["runs"] == 2  # runs 0 and 1 (the first aimed): k beyond any index or rank
    other = get_case("saturation-demo").design({})
    with pytest.raises(InvalidInput) as info:
        falsify("pendulum", 2, design=other)
    assert info.value.argument == "design"


@pytest.mark.parametrize("method", ["saturation", "ism"])
def test_from_matrices_gives_x0_the_plant_length(method):
    from ccbook import from_matrices

    A = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -3.0]]
    extra = {"C": [[1.0, 0.0, 0.0]]} if method == "ism" else {}
    case = from_matrices(method, A=A, B=[[0.0], [0.0], [1.0]], box=[2.0, 2.0, 2.0], u_max=5.0, **extra)
    setting = case.parse()
    start = setting["z0"] if method == "ism" else setting["x0"]
    assert len(start) == (4 if method == "ism" else 3) and start[0] == 0.5
    assert case.design(setting).feasible


def test_controllability_is_decided_by_pbh_when_ctrb_is_ill_conditioned():
    from control import ctrb

    from ccbook.sim.plants import require_controllable

    A, B = np.diag(np.arange(1.0, 11.0)), np.ones((10, 1))  # distinct modes, each reached by B
    sv = np.linalg.svd(ctrb(A, B), compute_uv=False)
    assert sv[-1] < 1e-9 * sv[0]  # the rank test alone would call it uncontrollable
    require_controllable(A, B)
    with pytest.raises(InvalidInput, match="λ = 2") as info:
        require_controllable(np.diag([1.0, 2.0]), np.array([[1.0], [0.0]]))
    assert "PBH" in info.value.problem


class _Started(Exception):
    """Raised by a stub where the work would start: every check must have come before it."""


def _stop(*args, **kwargs):
    raise _Started


def _axes(case, raw):
    """Two float parameters of ``case`` not in ``raw``, each a one-value axis at its default."""
    keys = [p.name for p in case.params if p.kind == "float" and p.name not in raw][:2]
    return [w for flag, k in zip(("--x", "--y"), keys) for w in (flag, f"{k}={case.param(k).default!r}:0:1")]


@pytest.mark.parametrize("name", case_names())
@settings(max_examples=6, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_sweep_and_falsify_check_hostile_settings_before_any_work(name, data, capsys, monkeypatch, tmp_path):
    import ccbook.studies._sweeps as sweeps
    from ccbook.cases._base import Case

    monkeypatch.setattr(sweeps, "ProcessPoolExecutor", _stop)
    monkeypatch.setattr(Case, "design", _stop)
    case = get_case(name)
    raw = data.draw(settings_of(case, max_keys=1))
    sets = [w for k, v in raw.items() for w in ("--set", f"{k}={_text(v)}")]
    for argv in (
        ["sweep", name, *_axes(case, raw), *sets, "--out", str(tmp_path / "map.csv"), "--json"],
        ["falsify", name, "--runs", "2", *sets, "--json"],
    ):
        try:
            code = main(argv)
        except _Started:
            capsys.readouterr()
            continue
        out, err = capsys.readouterr()
        assert code == 2 and err.count("\n") == 1 and "Traceback" not in err, (argv, code, err)
        assert _strict_json(out)["kind"] == "bad_input"
