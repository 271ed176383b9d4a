"""The case protocol: parsing once at the boundary, designs checked, the registry."""

import pytest

from ccbook.cases import Case, Param, case_names, get_case
from ccbook.cases._setting import Setting
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.sim._controllers import Linear
from ccbook.sim.plants import LinearPlant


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


# The protocol (issue 17): every entry point parses once at the boundary and checks a given design.
ENTRY_POINTS = (
    "parse",
    "design",
    "rebuild",
    "problem",
    "controller",
    "run",
    "simulate",
    "explore_compute",
    "explore_figure",
    "explore_render",
    "figures",
    "falsify_model",
)

#: a raw, partial mapping per case (numbers and text, as a notebook or --set gives them)
RAW = {
    "saturation-demo": {"u_max": 1.2, "t_final": "2"},
    "pendulum": {"u_max": 6.5},  # the example: it raised KeyError: 'controller'
    "ip-example": {"h": "0.3", "t_final": "2"},
    "et-example": {"u_max": 2.1, "t_final": "2"},
    "omr": {"gamma": 2.5, "t_final": "2"},
    "umr-lemniscate": {"kappa": 0.06, "t_final": "2"},
    "umr-sine": {"kappa": "0.06", "t_final": "2"},
    "umr-et": {"d_max": "0.004", "t_final": "2"},
}


def _counting_validate(case, monkeypatch) -> list:
    calls = []
    validate = case.validate
    monkeypatch.setattr(case, "validate", lambda values: (calls.append(dict(values)), validate(values))[1])
    return calls


def test_every_case_has_a_raw_partial_setting_here():
    assert sorted(RAW) == sorted(case_names())


@pytest.mark.parametrize("name", sorted(RAW))
def test_explore_compute_parses_a_raw_partial_mapping_once(name, monkeypatch):
    from ccbook.views._canvas import panel_figure

    case = get_case(name)
    calls = _counting_validate(case, monkeypatch)
    result = case.explore_compute(RAW[name])
    setting, first = result["setting"], len(calls)
    assert isinstance(setting, Setting) and setting.of(case) and first >= 1
    assert all(setting[key] == case.param(key).convert(raw) for key, raw in RAW[name].items())
    assert dict(setting) == {**case.defaults(), **dict(setting)} and calls[0] == dict(setting)
    assert case.check_design(result["design"], required=True) is result["design"]
    fig = panel_figure(case.explore_figsize)
    assert case.explore_render(case.explore_figure(fig, setting), result)  # the status detail
    again = case.explore_compute(setting)  # a parsed setting of this case passes unchanged
    assert again["setting"] is setting and len(calls) == 2 * first - 1


@pytest.mark.parametrize("name", sorted(RAW))
def test_every_entry_point_refuses_an_unknown_key_before_any_work(name):
    case, bad = get_case(name), {"bogus_key": 1.0}
    calls = [
        lambda: case.parse(bad),
        lambda: case.design(bad),
        lambda: case.rebuild(bad),
        lambda: case.problem(bad),
        lambda: case.controller(None, bad),
        lambda: case.run(None, bad),
        lambda: case.simulate(bad),
        lambda: case.explore_compute(bad),
        lambda: case.explore_figure(None, bad),
        lambda: case.figures(bad),
        lambda: case.falsify_model(bad, None),
    ]
    for call in calls:
        with pytest.raises(InvalidInput) as info:
            call()
        assert info.value.argument == "key" and info.value.value == "bogus_key"
    assert "_compiled" not in case.__dict__  # nothing was built


@pytest.fixture(scope="module")
def foreign():
    """A design of saturation-demo (refused by every other case) and one of pendulum (refused by it)."""
    return {"saturation-demo": get_case("pendulum").design(), "other": get_case("saturation-demo").design()}


@pytest.mark.parametrize("name", sorted(RAW))
def test_a_design_of_another_case_is_refused(name, foreign):
    case = get_case(name)
    design = foreign.get(name, foreign["other"])
    calls = [
        lambda: case.controller(design, {}),
        lambda: case.run(design, {}),
        lambda: case.simulate({}, design=design),
        lambda: case.falsify_model({}, design),
        lambda: case.explore_render(None, {"design": design}),
        lambda: case.run("not a design", {}),
    ]
    for call in calls:
        with pytest.raises(InvalidInput) as info:
            call()
        assert info.value.argument == "design"
    with pytest.raises(InvalidInput, match="a Design of case"):
        case.run(None, {})


def test_a_setting_of_another_case_is_refused():
    sine = get_case("umr-sine").parse()
    with pytest.raises(InvalidInput, match="a setting of another case") as info:
        get_case("umr-lemniscate").design(sine)
    assert info.value.argument == "setting" and info.value.value == "umr-sine"


def test_no_case_overrides_an_entry_point():
    from ccbook.cases import CASES
    from ccbook.cases.custom._case import CustomIsm, CustomSampled, CustomSaturation

    for cls in (*CASES.values(), CustomSaturation, CustomIsm, CustomSampled):
        own = [n for n in ENTRY_POINTS if getattr(cls, n) is not getattr(Case, n)]
        assert not own, f"{cls.__name__} overrides {own}: its hooks would see unparsed values"


class _Toy(Case):
    """ẋ = u under u = −x: the smallest case, to watch what the hooks receive."""

    name, controllers = "toy", ("linear",)
    params = (
        Param("x0", (1.0,), "initial state"),
        Param("x_bar", (2.0,), "box", low=0.0),
        Param("t_final", 1.0, "simulated time", low=0.0),
        Param("dt", 0.1, "step", low=0.0),
    )

    def __init__(self):
        self.seen = []

    def build_problem(self, setting, form):
        self.seen.append(setting)
        return "compiled"

    def solve_problem(self, problem, setting, *, form, solver):
        self.seen.append(setting)
        return Design("toy", form, {"K": [[-1.0]], "R": [[0.25]]})

    def plant(self, setting):
        self.seen.append(setting)
        return LinearPlant([[0.0]], [[1.0]])

    def _controller(self, design, setting, name=None):
        self.seen.append(setting)
        return Linear(design.matrices["K"])


def test_the_hooks_receive_the_parsed_setting():
    toy = _Toy()
    traj = toy.run(toy.design({"x0": "0.5"}), {"x0": "0.5", "t_final": "0.5"})
    assert traj.x.shape == (6, 1) and traj.x[0, 0] == 0.5 and traj.x[-1, 0] < 0.5
    assert len(toy.seen) == 4 and all(isinstance(s, Setting) and s.of(toy) for s in toy.seen)
    assert [s["t_final"] for s in toy.seen] == [1.0, 1.0, 0.5, 0.5]  # build, solve; law, plant
    with pytest.raises(InvalidInput, match="no falsification hook"):
        toy.falsify_model({}, toy.design())
