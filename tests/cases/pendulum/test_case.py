"""The pendulum case: certificate by simulation, the controllers' behaviour, CLI and panel."""

import json
import math

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.cli import main
from ccbook.core.sets import Ellipsoid
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.sim._disturbances import Constant, RandomPiecewise, WorstCase
from ccbook.thesis.ch3 import PENDULUM as THESIS


@pytest.fixture(scope="module")
def case():
    return get_case("pendulum")


def test_certificate_by_simulation_from_the_boundary(case, rng):
    params = case.parse({"t_final": 6.0})
    design = case.design(params)
    assert design.certified, design.failures()
    safe, box = Ellipsoid(design.matrices["R"]), case.polytope(params)
    starts = np.vstack([safe.sample_boundary(rng, 5) * (1 - 1e-9), params["z0"]])
    w_bar = params["w_bar"]
    e2R = np.array([[0.0, 1.0, 0.0]]) @ design.matrices["R"]
    for z in starts:
        for delta_p, w in (
            (0.1734, Constant([w_bar])),
            (-0.1734, Constant([-w_bar])),
            (0.1734, WorstCase(e2R, w_bar)),
            (-0.1734, RandomPiecewise(w_bar, 0.05, rng, t_final=6.0)),
        ):
            for controller in ("ism", "ism-continuous"):
                traj = case.run(
                    design, dict(params, delta_p=delta_p), z, controller=controller, disturbance=w
                )
                assert np.max(box.max_constraint(traj.x)) <= 1.0
                assert np.max(np.abs(traj.u)) <= params["u_max"]
                assert np.max(safe.level(traj.x)) <= 1.0 + 1e-6


def test_ism_removes_the_biased_disturbance_and_the_linear_part_does_not(case):
    params = case.parse({"t_final": 20.0})
    design = case.design(params)
    late = {}
    for name in case.controllers:
        traj, m = case.simulate(params, name, design)
        late[name] = np.max(np.abs(params["r"] - traj.x[-3000:, 0]))
    assert late["ism"] < 2e-4
    assert late["ism-continuous"] < 2e-3
    assert late["linear"] > 1e-2


def test_thesis_simulation_gain_breaks_the_x2_bound_without_ism(case):
    params = case.parse({})
    design = case.design(params)
    linear = case.run(case.with_gain(design, THESIS["K_sim"]), params, controller="linear")
    ism = case.run(case.with_gain(design, THESIS["K_sim"]), params, controller="ism")
    x2_bar = params["x_bar"][1]
    assert linear.x[:, 1].max() > x2_bar and ism.x[:, 1].max() < x2_bar


def test_thesis_form_safe_set_is_not_invariant(case, rng):
    params = case.parse({"form": "thesis", "t_final": 6.0})
    design = case.design(params)
    safe = Ellipsoid(design.matrices["R"])
    worst = 0.0
    for z in safe.sample_boundary(rng, 6) * 0.999:
        traj = case.run(design, params, z, controller="ism", disturbance=Constant([-4.0]))
        worst = max(worst, float(np.max(safe.level(traj.x))))
    assert worst > 1.0  # a run leaves the printed form's "safe" set


def test_bad_and_infeasible_settings(case):
    for key, value in (("u_max", "0"), ("w_bar", "-1"), ("r", "1.0"), ("alpha", "nan"), ("z0", "1,0,0")):
        with pytest.raises(InvalidInput) as info:
            case.parse({key: value})
        assert info.value.argument in (key, "z0", "r")
    with pytest.raises(InfeasibleDesign, match="exceeds u_max"):
        case.design(case.parse({"u_max": "2", "w_bar": "6"}))


def test_cli_design_and_simulate(capsys):
    assert main(["design", "pendulum", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["feasible"] and out["form"] == "valid" and out["checks"]["x0_in_safe_set"]
    assert {"R", "P", "K", "P_r"} <= set(out["matrices"]) and out["scalars"]["u_Imax"] > 0
    assert main(["design", "pendulum", "--form", "thesis", "--json"]) == 4
    thesis = json.loads(capsys.readouterr().out)
    assert thesis["form"] == "thesis" and thesis["feasible"] and not thesis["certified"]
    failed = {h["name"]: h["value"] for h in thesis["hypotheses"] if not h["passed"]}
    assert list(failed) == ["valid (23a) at the printed-form point"] and failed[list(failed)[0]] > 1.0
    assert main(["design", "pendulum", "--set", "u_max=2", "--set", "w_bar=6"]) == 3
    assert "exceeds u_max" in capsys.readouterr().err
    assert main(["simulate", "pendulum", "--controller", "linear", "--json", "--set", "t_final=3"]) == 0
    m = json.loads(capsys.readouterr().out)["metrics"]
    assert m["max_abs_u"][0] > 0 and m["updates"] == 3000
    assert m["certified"] is False  # the certificate covers the ISM law (18), not u = Kx
    for controller, covered in (("ism", True), ("ism-continuous", False)):
        argv = ["simulate", "pendulum", "--controller", controller, "--json", "--set", "t_final=1"]
        assert main(argv) == 0
        assert json.loads(capsys.readouterr().out)["metrics"]["certified"] is covered


def test_panel_keeps_the_last_good_design_and_shows_the_map():
    from ccbook.cases import explore_case

    panel = explore_case("pendulum", t_final=3.0)
    assert panel.error is None and "★" not in panel.map_view.value  # the map waits for its button
    panel.map_button.click()
    assert "★" in panel.map_view.value and panel.map_progress.value == panel.map_progress.max
    good = panel.result
    panel.controls["u_max"].value = 2.0
    panel.controls["w_bar"].value = 8.0
    assert panel.error is not None and "exceeds u_max" in panel.status.value and panel.result is good
    panel.controls["u_max"].value = 7.0
    panel.controls["w_bar"].value = 3.0
    assert panel.error is None and panel.result is not good


def test_cli_writes_the_counterparts_of_figures_5_to_13(tmp_path, capsys):
    assert main(["figures", "3", "--out", str(tmp_path)]) == 0
    names = sorted(p.stem for p in tmp_path.glob("*.png"))
    assert [n[:10] for n in names] == [f"ch03_fig{k:02d}" for k in range(5, 14)]


def test_the_disturbance_input_d_is_part_of_the_certificate(case, capsys):
    # D = (0, 2): the matched part doubles, and the gain rho must carry it
    params = case.parse({"D": "0,2"})
    design = case.design(params)
    assert design.checks["matched_bound"].value >= 2 * case.plant(params).J * params["w_bar"]
    assert design.scalars["w_bar"] + design.scalars["alpha"] > design.checks["matched_bound"].value
    assert design.checks["matched_bound"].passed
    # printed form: it ignores D; a non-matched D fails a named hypothesis
    thesis = case.design(case.parse({"D": "0.3,1", "form": "thesis"}))
    assert not thesis.certified and not thesis.checks["matching_condition"].passed
    assert main(["design", "pendulum", "--set", "D=0,2", "--set", "form=thesis"]) == 4
    assert "FAILS matched_bound" in capsys.readouterr().out
    # valid form: the unmatched part enters the LMIs; D = (0.3, 1) at w_bar = 4 has no certificate
    assert main(["design", "pendulum", "--set", "D=0.3,1", "--json"]) == 3
    capsys.readouterr()
    small = case.design(case.parse({"D": "0.02,1", "gamma": "20"}))
    assert small.certified and small.checks["attractive_in_safe_set"].passed


@pytest.mark.parametrize("r", [0.0, 1e-9, -1e-7])
def test_a_reference_at_or_near_zero_is_designed_for_the_floor(case, r):
    """r = 0 has no (23d) r²X2 ⪰ X1; the LMIs use r̄ = ±R_FLOOR of the range, which covers every |r| ≤ r̄."""
    from ccbook.methods.ism._theorem1 import R_FLOOR

    setting = case.parse({"r": r})
    problem = case.build_problem(setting, "valid")
    r_bar = problem.design_reference(r)
    assert abs(r_bar) == pytest.approx(R_FLOOR * 0.5 * (problem.r_range[1] - problem.r_range[0]))
    assert math.copysign(1.0, r_bar) == math.copysign(1.0, r)
    assert problem.design_reference(math.pi / 18) == math.pi / 18  # the default is used as it is
    design = case.design(setting)
    assert design.certified, design.failures()
    assert design.params["r"] == r  # the record keeps the user's reference
