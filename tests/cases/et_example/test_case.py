"""Case et-example: the whole chain, its certificate by simulation, the CLI and the Explore panel."""

import json
import subprocess
import sys

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.cli import main
from ccbook.core.sets import Ellipsoid
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.sim._disturbances import WorstCase
from ccbook.sim.plants import EtExamplePlant


@pytest.fixture(scope="module")
def example():
    case = get_case("et-example")
    params = case.parse({})
    return case, params, case.chain(params)


def test_default_chain_is_solved_but_two_hypotheses_of_theorem_3_fail(example):
    _, _, chain = example
    design = chain["design"]
    assert design.feasible and not design.certified
    # Lemma 8 analyses u = Kx(t_k), the law sends σ(Kx(t_k)): max |Kx|/u_max over ℰ(R) is 1.36;
    # x(0) lies on ∂ℰ(R), so it is not in ℰ(R) − ℰ(R_s)
    assert set(design.failures()) == {"hold_unsaturated", "x0_in_threshold_set"}
    assert 1.3 < design.checks["hold_unsaturated"].value < 1.4
    assert design.checks["x0_in_threshold_set"].value == pytest.approx(chain["x0_threshold_level"])
    assert design.scalars["h_bar"] > 0.05 and chain["check"]["passed"]
    for key in ("R", "P", "K", "K2", "P1", "P2", "P_c", "R_s"):
        assert key in design.matrices
    assert Ellipsoid(design.matrices["P"]).contains_ellipsoid(Ellipsoid(design.matrices["P_c"]))


def test_switched_loop_from_the_threshold_boundary_with_worst_case_w(example):
    """From ∂(ℰ(R) − ℰ(R_s)), |w| ≤ w_max pushing xᵀRx up: ℰ(R), the box, |u| ≤ u_max, gaps ≥ h_min."""
    case, params, chain = example
    design = chain["design"]
    R, edge = design.matrices["R"], chain["edge"]
    box = case.polytope(params)
    worst = WorstCase(EtExamplePlant.D.T @ R, params["w_max"])
    for x0 in edge[:: max(1, len(edge) // 8)]:
        run = case.run(design, dict(params, t_final=6.0), x0, controller="switched", disturbance=worst)
        assert Ellipsoid(R).level(run.x).max() <= 1.0
        assert np.all(box.contains(run.x)) and np.abs(run.u).max() <= params["u_max"]
        assert np.diff(run.updates).min() >= params["h_min"] - 1e-9


def test_event_law_from_the_safe_set_boundary_stays_safe(example):
    """Outside the theorem's hypothesis (x(0) on ∂ℰ(R)), still checked: the event law keeps ℰ(R)."""
    case, params, chain = example
    design = chain["design"]
    R = design.matrices["R"]
    worst = WorstCase(EtExamplePlant.D.T @ R, params["w_max"])
    for x0 in 0.999 * Ellipsoid(R).boundary(9)[:-1]:
        run = case.run(design, dict(params, t_final=6.0), x0, controller="event", disturbance=worst)
        assert Ellipsoid(R).level(run.x).max() <= 1.0
        assert np.abs(run.u).max() <= params["u_max"]


def test_event_triggering_saves_communication(example):
    case, params, chain = example
    for name in ("event", "switched"):
        _, m = case.simulate(params, name, chain["design"])
        assert m["updates"] < m["periodic_h_min_updates"]
        assert m["min_inter_update"] >= params["h_min"] - 1e-9
        assert m["max_constraint"] <= 1.0 and m["max_safe_level"] <= 1.0 + 1e-9


@pytest.mark.parametrize(
    "overrides, argument",
    [
        ({"h_min": "0"}, "h_min"),
        ({"h_min": "-0.1"}, "h_min"),
        ({"w_max": "-0.1"}, "w_max"),
        ({"rho": "0"}, "rho"),
    ],
)
def test_bad_parameters(overrides, argument):
    with pytest.raises(InvalidInput) as info:
        get_case("et-example").parse(overrides)
    assert info.value.argument == argument


@pytest.mark.parametrize(
    "overrides, form, lemma",
    [
        ({"w_max": "0.45"}, "valid", "Lemma 7"),
        ({}, "thesis", "Lemma 7"),
        ({"kappa2": "1.0"}, "valid", "Lemma 9"),
    ],
)
def test_an_infeasible_setting_names_its_lemma(overrides, form, lemma):
    case = get_case("et-example")
    with pytest.raises(InfeasibleDesign) as info:
        case.chain(case.parse(overrides), form)
    assert info.value.case == lemma and lemma in str(info.value)


def test_a_certified_setting_imposes_the_input_bound_and_the_x0_ball():
    case = get_case("et-example")
    overrides = {"input_bound": "true", "u_max": "4", "lpv_scale": "0.7", "h_min": "0.01"}
    overrides.update(kappa1="0.2", gamma2="10", w_max="0.1", gamma="0.1")
    chain = case.chain(case.parse(overrides))
    design = chain["design"]
    assert design.certified, design.failures()
    assert "Lemma 7 |Kx| ≤ u_max" in design.margins and design.checks["hold_unsaturated"].value <= 1.0
    R, eps = design.matrices["R"], design.scalars["varepsilon"]
    ball = Ellipsoid(np.eye(2) / eps**2, np.array(case.parse(overrides)["x0"]))
    assert Ellipsoid(R).max_level_on(ball) <= 1.0 and chain["lemma7"].params["x0_ball"] >= eps
    assert (
        main(["design", "et-example", *sum((["--set", f"{k}={v}"] for k, v in overrides.items()), [])]) == 0
    )


def test_the_printed_form_is_judged_by_the_valid_conditions():
    case = get_case("et-example")
    design = case.design(case.parse({"form": "thesis", "shift": "0.5"}))
    assert design.feasible and not design.certified
    failed = set(design.failures())
    assert {"valid (70a) at the printed-form point", "valid Lemma 9"} <= failed
    assert design.checks["valid (70a) at the printed-form point"].value > 0


@pytest.mark.parametrize(
    "overrides, failed",
    [
        ({"h_min": "0.1"}, "Lemma 8 (72)"),
        ({"gamma2": "1.0"}, "Lemma 8 (72)"),
        ({"gamma2": "5.0"}, "Lemma 8 (77)"),
    ],
)
def test_a_failed_lemma8_leaves_the_design_uncertified(overrides, failed):
    case = get_case("et-example")
    design = case.chain(case.parse(overrides))["design"]
    assert not design.certified and failed in design.failures()


def test_cli_design_simulate_and_infeasible_exit():
    proc = subprocess.run(
        [sys.executable, "-m", "ccbook", "design", "et-example", "--json"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 4, proc.stderr  # solved, not certified (the defaults: see above)
    out = json.loads(proc.stdout)
    assert out["feasible"] is True and out["certified"] is False and out["form"] == "valid"
    failed = [h["name"] for h in out["hypotheses"] if not h["passed"]]
    assert failed == ["hold_unsaturated", "x0_in_threshold_set"]
    assert {"R", "P", "K", "K2"} <= set(out["matrices"]) and out["scalars"]["h_bar"] > 0.05
    assert all(v < 0 for v in out["checks"]["lmi_margins"].values())
    proc = subprocess.run(
        [sys.executable, "-m", "ccbook", "design", "et-example", "--set", "w_max=0.45"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 3 and "Lemma 7" in proc.stderr and proc.stderr.count("\n") == 1


@pytest.mark.parametrize("controller", ["switched", "event", "periodic"])
def test_cli_simulate_metrics(controller, capsys):
    assert main(["simulate", "et-example", "--json", "--controller", controller, "--set", "t_final=4"]) == 0
    m = json.loads(capsys.readouterr().out)["metrics"]
    assert m["updates"] > 1 and m["min_inter_update"] >= 0.05 - 1e-9
    assert m["max_abs_u"][0] <= 2.0


def test_cli_form_key_selects_the_printed_form(capsys):
    """The printed (72) needs A_ψ Hurwitz in its (1, 1) block: with A_max = 0.5 it is not certified."""
    assert main(["design", "et-example", "--set", "form=thesis", "--set", "shift=0.5"]) == 4
    out = capsys.readouterr().out
    assert "form thesis" in out and "NOT CERTIFIED" in out and "FAILS Lemma 8 (72)" in out
    assert main(["design", "et-example", "--set", "h_min=0.1"]) == 4
    assert "FAILS Lemma 8 (72)" in capsys.readouterr().out


def test_explore_panel_runs_and_keeps_the_last_drawing(example):
    from ccbook.cases import explore_case

    panel = explore_case("et-example")
    assert panel.error is None and "h̄" in panel.status.value
    assert {"h_min", "u_max", "w_max", "rho", "kappa1", "gamma2", "kappa2", "gamma3", "form"} <= set(
        panel.controls
    )
    good = panel.result
    panel.controls["w_max"].value = 0.45  # Lemma 7 fails there
    assert panel.error is not None and "Lemma 7" in panel.status.value and panel.result is good
    panel.controls["w_max"].value = 0.28
    assert panel.error is None and panel.result is not good
    panel.controls["h_min"].value = 0.1  # Lemma 8 fails: drawn, but not certified
    assert panel.state == "not certified" and "not certified" in panel.status.value
    assert "Lemma 8" in panel.status.value


def test_cli_figures_of_chapter_5(tmp_path, capsys):
    assert main(["figures", "5", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert {"ch05_fig20_states.png", "ch05_fig21_control.png", "ch05_fig22_phase.png"} <= set(names)
    assert all((tmp_path / n).stat().st_size > 10_000 for n in names)


def test_a_wider_state_box_is_a_new_problem_and_keeps_the_design_inside_it():
    case = get_case("et-example")
    params = case.parse({"x_bar": "1.8,0.9", "lpv_scale": "0.72"})
    chain = case.chain(params)
    assert chain["design"].feasible and chain["design"].checks["safe_set_in_constraints"].passed
    assert case.polytope(params).contains_ellipsoid(Ellipsoid(chain["design"].matrices["R"]))
    assert len(case._compiled) == 1


def test_periodic_law_alone_from_the_switching_set_boundary_with_worst_case_w(example):
    """The worst-case simulation check of h̄: (78) every h̄ from ∂ℰ(P) ends in ℰ(P_c) ⊂ ℰ(P)."""
    case, params, chain = example
    design = chain["design"]
    P, P_c = design.matrices["P"], design.matrices["P_c"]
    worst = WorstCase(EtExamplePlant.D.T @ P_c, params["w_max"])
    for x0 in Ellipsoid(P).boundary(7)[:-1]:
        run = case.run(design, dict(params, t_final=10.0), x0, controller="periodic", disturbance=worst)
        assert np.all(case.polytope(params).contains(run.x)) and np.abs(run.u).max() <= params["u_max"]
        assert Ellipsoid(P_c).level(run.x[-2000:]).max() <= 1.0
        assert np.allclose(np.diff(run.updates), design.scalars["h_bar"], atol=1.5e-3)


def _replay(traj, design, params, switched: bool) -> list[int]:
    """The steps at which Algorithm 5.1 ((73) with h_min), or the switch (68), sends on the recorded run.

    An independent reading of the rules in numpy on the recorded states: outside ℰ(P) (everywhere for
    the event law) σ(Kx) replaces the held value when W(held) > ρ W(σ(Kx)), h_min after the last update;
    inside, K2 x every h̄; a change of mode sends as soon as h_min allows. Checks the held input too.
    """
    K, K2, R, P = (design.matrices[k] for k in ("K", "K2", "R", "P"))
    s_row = (EtExamplePlant.B.T @ R)[0]
    u_max, h_min, h_bar = params["u_max"], params["h_min"], design.scalars["h_bar"]
    sent, held, last, mode = [], None, -np.inf, -1.0
    for k, (t, x) in enumerate(zip(traj.t[:-1], traj.x[:-1])):
        inside = switched and x @ P @ x <= 1.0
        now = float(np.clip(K[0] @ x, -u_max, u_max))
        if held is None or (switched and t - last >= h_min * (1 - 1e-9) and float(inside) != mode):
            send = True
        elif t - last < h_min * (1 - 1e-9):
            send = False
        elif inside:
            send = t - last >= h_bar * (1 - 1e-9)
        else:
            s_e = 1.0 / (1.0 - x @ R @ x)
            send = s_e * (s_row @ x) * np.clip(held, -u_max, u_max) > params["rho"] * s_e * (s_row @ x) * now
        if send:
            held, last, mode = (float(K2[0] @ x) if inside else now), t, float(inside)
            sent.append(k)
        assert traj.u[k, 0] == pytest.approx(held, rel=1e-12, abs=1e-12)
    return sent


@pytest.mark.parametrize("name", ["switched", "event"])
def test_the_laws_send_where_the_rules_say(example, name):
    """The default run sends exactly at the steps the rules (73) and (68) name, never closer than h_min."""
    case, params, chain = example
    traj = case.run(chain["design"], params, controller=name)
    steps = np.rint(traj.updates / params["dt"]).astype(int)
    assert steps.tolist() == _replay(traj, chain["design"], params, name == "switched")
    assert np.diff(traj.updates).min() >= params["h_min"] - 1e-9 and 20 < steps.size < 200
