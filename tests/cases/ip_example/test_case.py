"""Case ip-example: the certified closed loop for every thesis h, inclusion, the blind controller, the CLI."""

import json

import numpy as np
import pytest

from ccbook.cases import explore_case, get_case
from ccbook.cases.ip_example import inclusion_violations
from ccbook.cli import main
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.sim._disturbances import RandomPiecewise

HS = [0.1, 0.2, 0.3, 0.5]


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def designs(case):
    return {h: case.design(case.parse({"h": h})) for h in HS}


@pytest.mark.parametrize("h", HS)
def test_switched_law_keeps_state_input_and_inclusion(case, designs, h):
    params = case.parse({"h": h})
    assert designs[h].certified, designs[h].failures()
    traj, m = case.simulate(params, "switched", designs[h])
    assert m["max_constraint"] <= 1.0 and m["max_abs_u"][0] <= params["u_max"]
    assert m["inclusion_violations"] == 0 and m["max_sample_gap"] <= 0.0
    assert 0 < m["mpc_steps"] < m["samples"] and len(m["switching_times"]) >= 1
    assert m["max_level_in_safe_set"] <= 1.0  # once inside ℛ the predictor stayed there
    assert m["final_error_norm"] < 0.5


@pytest.mark.parametrize("h", HS)
def test_inclusion_under_random_admissible_disturbances_and_initial_states(case, designs, h, rng):
    params = case.parse({"h": h, "t_final": 6.0})
    z0 = np.array(params["z0"])
    for _ in range(3):
        x0 = rng.uniform(z0[:2], z0[2:])
        w = RandomPiecewise(params["w_hi"], rng.uniform(0.01, 0.5), rng, t_final=6.0, lower=params["w_lo"])
        traj = case.run(designs[h], params, x0, controller="switched", disturbance=w)
        assert inclusion_violations(traj) == 0
        assert np.all(case.polytope(params).contains(traj.x))


def test_a_disturbance_outside_the_assumed_bounds_breaks_the_inclusion(case, designs):
    params = case.parse({"w_bias": 2.0, "t_final": 4.0})  # w ≈ 2 ≫ w_hi = 0.25
    traj = case.run(designs[0.2], params, controller="switched")
    assert inclusion_violations(traj) > 0  # the check can fail: Assumption 4 matters


def test_the_controller_ignores_the_state_it_is_given(case, designs):
    params = case.parse({})
    a = case.controller(designs[0.2], params, "switched")
    b = case.controller(designs[0.2], params, "switched")
    a.reset()
    b.reset()
    rng = np.random.default_rng(0)
    for k in range(1500):
        t = k * 1e-3
        assert a(t, (5.0, 5.0)) == b(t, tuple(rng.normal(scale=100.0, size=2)))


@pytest.mark.parametrize("form", ["valid", "dissipation"])
def test_printed_model_reading_has_no_design(case, form):
    params = case.parse({"c21": 0.2, "tuning": "grid", "form": form})
    assert case.predictor(params).width_abscissa() > 0
    with pytest.raises(InfeasibleDesign):
        case.design(params)


@pytest.mark.parametrize(
    "overrides, argument",
    [
        ({"w_lo": 0.3}, "w_lo"),
        ({"z0": "5.5,3.2,6.8,6.9"}, "z0"),
        ({"z0": "3.2,3.2,4.8,6.9"}, "z0"),
        ({"N": 0}, "N"),
        ({"h": 0}, "h"),
        ({"h": -0.1}, "h"),
        ({"h": 0.2005}, "h"),
    ],
)
def test_bad_parameters(case, overrides, argument):
    with pytest.raises(InvalidInput) as info:
        case.parse(overrides)
    assert info.value.argument == argument


def test_cli_simulate_reports_inclusion_and_mpc_steps(capsys):
    for controller in ("switched", "mpc", "feedback"):
        assert (
            main(["simulate", "ip-example", "--json", "--controller", controller, "--set", "t_final=3"]) == 0
        )
        out = json.loads(capsys.readouterr().out)
        m = out["metrics"]
        assert out["controller"] == controller and m["inclusion_violations"] == 0
        assert m["samples"] == 15 and m["updates"] == 15
        assert m["mpc_steps"] == {"switched": m["mpc_steps"], "mpc": 15, "feedback": 0}[controller]


@pytest.mark.parametrize(
    "args, code, words",
    [
        (("simulate", "ip-example", "--set", "w_lo=0.5"), 2, "w_lo"),
        (("simulate", "ip-example", "--set", "N=0"), 2, "N"),
        (("design", "ip-example", "--set", "z0=0,0,1,1"), 2, "z0"),
        (("design", "ip-example", "--form", "thesis", "--set", "alpha=1e4"), 3, "lemma 6"),
        (("design", "ip-example", "--set", "w_lo=-0.5", "--set", "w_hi=0.5"), 3, "hint"),
    ],
)
def test_cli_errors(args, code, words, capsys):
    assert main(list(args)) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err


def test_explore_panel_runs_and_reports(case):
    panel = explore_case("ip-example", t_final=3.0)
    assert panel.error is None and "inclusion violations 0" in panel.status.value
    good = panel.result
    assert "Certified" in panel.status.value and "valid form" in panel.status.value
    panel.controls["w_hi"].value = 0.5
    good = panel.result
    panel.controls["w_lo"].value = -0.5  # with w in [-0.5, 0.5] no λ gives invariance on every piece
    assert panel.error is not None and panel.result is good
    panel.controls["w_lo"].value = -0.15
    panel.controls["h"].value = 0.1  # certified at h = 0.1 too (the old fixed tuning had no design there)
    assert panel.error is None and panel.result is not good and "Certified" in panel.status.value
