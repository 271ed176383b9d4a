"""Chapter 6: the OMR model, the per-axis designs with the Coriolis hypothesis, the closed loop."""

import json
import math

import numpy as np
import pytest

from ccbook.cases.omr._printed import decay_bound, printed_rows
from ccbook.cli import main
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.sim.plants._omr import OmrModel, OmrPlant
from ccbook.sim.plants._omr_signals import OmrPerturbation, TanhSteps
from ccbook.thesis import ch6


@pytest.fixture(scope="module")
def model():
    return OmrModel(**ch6.table1())


def test_mass_matrix_is_diagonal_and_matches_the_printed_formulas(model):
    E = model.E()
    np.testing.assert_allclose(E @ E.T, np.diag([1.5, 1.5, 3 * model.L**2]) / model.r**2, atol=1e-9)
    M = model.matrices()["M"]
    np.testing.assert_allclose(M, np.diag([model.M1, model.M2, model.M3]), atol=1e-12)
    t = ch6.table1()
    a1 = t["I2"] + t["Jm"] * t["re"] ** 2
    assert model.M1 == pytest.approx(t["m1"] + 3 * t["m2"] + 3 * a1 / (2 * t["r"] ** 2))
    A, B, _ = model.subsystem("x")
    assert A[1, 1] == pytest.approx(-3 * model.a3 / (2 * t["r"] ** 2) / model.M1)
    assert B[1, 0] == pytest.approx(1 / model.M1)


def _refs():
    return [TanhSteps(0.3, 20, 200, steps=ch6.REFERENCE["steps"][a]) for a in ("x", "y", "theta")]


@pytest.mark.parametrize("coriolis", ["eq90", "eq91"])
@pytest.mark.parametrize("compiled", [False, True])
def test_kernel_plant_equals_the_matrix_form_of_90_with_coriolis(model, compiled, coriolis):
    """The kernel (plain Python through the engine's call, or compiled) against M⁻¹ of (90), per reading."""
    from ccbook.sim.plants._omr import omr_rhs

    plant = OmrPlant(model, _refs(), (314.0, 314.0, 48.0), delta_I=0.07, coriolis=coriolis)
    rng = np.random.default_rng(3)
    for t in rng.uniform(0.0, 70.0, 20):
        z, u, w = rng.uniform(-3, 3, 9), rng.uniform(-400, 400, 3), rng.uniform(-2, 2, 3)
        if compiled:
            dz = np.empty(9)
            omr_rhs(plant.kernel, t, z, u, w, dz)
        else:
            dz = np.array(plant(t, tuple(z), tuple(u), tuple(w)))
        np.testing.assert_allclose(dz[[1, 4, 7]], plant.matrix_rhs(z, u, w), rtol=1e-10, atol=1e-10)
        np.testing.assert_array_equal(dz[[0, 3, 6]], z[[1, 4, 7]])
        refs = np.array([ref.values(t) for ref in plant.references])
        np.testing.assert_allclose(dz[[2, 5, 8]], refs - z[[0, 3, 6]], rtol=0, atol=1e-12)
    coupled = plant(0.0, (0, 1.0, 0, 0, 1.0, 0, 0, 2.0, 0), (0, 0, 0), (0, 0, 0))
    k = {"eq90": 2.0, "eq91": 1.0}[coriolis] * model.a2  # (90) prints 2·a2, (91a) uses a2
    assert coupled[1] - plant.kernel.c1 == pytest.approx(-k / model.M1 * 2.0)  # −(k/M1) θ̇ ẏ
    assert coupled[4] - plant.kernel.c2 == pytest.approx(k / model.M2 * 2.0)  # +(k/M2) θ̇ ẋ
    printed = 4.0 / model.r**2 * (model.I2 + model.Jm * model.re**2)  # the C(ξ̇) of (90)
    assert model.matrices(1.0, coriolis)["C"][0, 1] == pytest.approx(
        printed if coriolis == "eq90" else printed / 2
    )


def test_tanh_references_step_at_k_phi_over_omega():
    r1 = TanhSteps(0.3, 20.0, 200.0, steps=ch6.REFERENCE["steps"]["x"])
    r2 = TanhSteps(0.3, 20.0, 200.0, steps=ch6.REFERENCE["steps"]["y"])
    np.testing.assert_allclose(r1.switch_times(), [10, 30, 60])
    np.testing.assert_allclose(r2.switch_times(), [20, 40])
    np.testing.assert_allclose(r1.values([0, 20, 45, 70]), [0.3, -0.3, 0.3, -0.3], atol=1e-12)
    np.testing.assert_allclose(r2.values([0, 30, 50]), [0.3, -0.3, 0.3], atol=1e-12)
    assert r1(20.0) == pytest.approx(-0.3)
    assert r1.bound() == pytest.approx(0.3) and r1.peak_rate() == pytest.approx(6.0)
    t = np.linspace(9.5, 10.5, 20001)
    assert np.max(np.abs(np.gradient(r1.values(t), t))) == pytest.approx(6.0, rel=1e-3)


def test_default_design_is_certified_with_the_coriolis_hypothesis(case, design):
    assert design.feasible and design.certified
    assert case.parse({})["coriolis"] == "eq90"  # the larger coefficient, 2·a2
    cor = design.checks["coriolis_bound"]
    assert cor.passed and cor.value == pytest.approx(2 * case.model.a2 * 3.0 * 3 * math.pi, rel=1e-6)
    assert "(90)" in cor.detail
    assert design.checks["applied_law"].passed
    names = {h["name"] for h in design.hypotheses()}
    for needed in ("xy: (20)", "theta: (20)", "xy: x0_in_safe_set", "perturbation_bound", "LMI xy: (23a)"):
        assert needed in names
    assert design.scalars["w_bar_xy"] == pytest.approx(2.0 + 2 * case.model.a2 * 3.0 * 3 * math.pi)


@pytest.mark.parametrize(
    ("coriolis", "alpha", "certified"),
    [("eq90", 1.0, True), ("eq90", 60.0, False), ("eq91", 1.0, True), ("eq91", 60.0, True)],
)
def test_coriolis_reading_is_named_and_the_printed_alpha_fails_under_90(case, coriolis, alpha, certified):
    """(90)'s 2·a2 needs 120.3 N on the safe sets, (91)'s a2 60.1 N; with α = 60, (20) fails under (90)."""
    d = case.design(case.parse({"coriolis": coriolis, "alpha_xy": alpha}))
    k = {"eq90": 2.0, "eq91": 1.0}[coriolis] * case.model.a2
    cor = d.checks["coriolis_bound"]
    assert cor.passed and cor.value == pytest.approx(k * 3.0 * 3 * math.pi, rel=1e-6)
    assert ("(90)" if coriolis == "eq90" else "(91a)") in cor.detail
    assert d.scalars["w_bar_xy"] == pytest.approx(2.0 + k * 3.0 * 3 * math.pi)
    assert d.feasible and d.certified is certified
    assert d.failures() == ([] if certified else ["xy: (20)"])
    assert (d.checks["xy: (20)"].value > 188.4217) is not certified
    assert case.plant(case.parse({"coriolis": coriolis})).kernel.k1 == pytest.approx(k / case.model.M1)


def test_continuous_ism_is_solved_not_certified(case):
    d = case.design(case.parse({"controller": "ism-continuous"}))
    assert d.feasible and not d.certified and d.failures() == ["applied_law"]
    assert "(25)" in d.checks["applied_law"].detail and d.checks["applied_law"].value > 0


@pytest.mark.parametrize("setting", [{"v_max": 4.0}, {"omega_max": 12.0}, {"v_c": 2.0}])
def test_coriolis_hypothesis_fails_when_the_velocity_bounds_do_not_cover_the_safe_sets(case, setting):
    d = case.design(case.parse(setting))
    assert d.feasible
    assert not d.checks["coriolis_bound"].passed
    assert not d.certified and d.failures() == ["coriolis_bound"]
    assert json.loads(json.dumps(d.to_dict()))["certified"] is False


def test_perturbation_above_the_design_bound_is_not_certified(case):
    d = case.design(case.parse({"w_scale": 1.5}))
    assert d.feasible and not d.certified and d.failures() == ["perturbation_bound"]


def test_closed_loop_keeps_constraints_and_safe_sets_under_the_worst_admissible_perturbation(case, design):
    params = case.parse({"t_final": 25.0})
    bound = (params["w_bar_xy"], params["w_bar_xy"], params["w_bar_theta"])

    def push_out(t, z):  # |w_j| = w̄_j, always pushing the velocity outwards
        return tuple(b if z[3 * j + 1] >= 0 else -b for j, b in enumerate(bound))

    for w in (None, push_out):
        traj = case.run(design, params, controller="ism", disturbance=w)
        assert not traj.diverged
        assert np.max(case.constraints(params).max_constraint(traj.x)) <= 1.0
        for j, group in enumerate(("xy", "xy", "theta")):
            z = traj.x[:, 3 * j : 3 * j + 3]
            levels = np.einsum("ij,jk,ik->i", z, design.matrices[f"R_{group}"], z)
            assert levels.max() <= 1.0
        assert np.all(np.abs(traj.u) <= np.array([314.0362, 314.0362, 48.8526]) + 1e-9)
        assert np.max(np.abs(traj.x[:, [4]])) <= 3.0 and np.max(np.abs(traj.x[:, 7])) <= 3 * math.pi


def test_tracks_a_constant_reference_to_a_small_neighbourhood(case, design):
    params = case.parse({"ref_phi": 0.0, "t_final": 60.0})
    traj = case.run(design, params, controller="ism")
    err = case.errors(traj, params)
    assert np.max(np.abs(err[-1000:])) < 0.01
    assert np.max(np.abs(err[: traj.t.size // 10, 0])) > 0.5  # it did have to travel


def test_simulate_metrics_for_the_cli(case):
    params = case.parse({"t_final": 5.0})
    _, m = case.simulate(params)
    assert set(m["rms"]) == {"e_xy", "e_theta"}
    assert m["u_max"] == [314.0362, 314.0362, 48.8526]
    assert m["max_constraint"] <= 1.0 and len(m["max_abs_u"]) == 3
    assert all(level <= 1.0 for level in m["max_level"].values())


def test_printed_numbers_beside_the_two_forms(case):
    rows = {(r["group"], r["form"]): r for r in printed_rows(case)}
    assert rows[("theta", "thesis")]["max_eig_23a"] < 0  # the printed θ design satisfies the printed (23a)
    assert rows[("theta", "valid")]["max_eig_23a"] > 0  # but not the valid one
    assert rows[("xy", "thesis")]["max_eig_23a"] > 0 and rows[("xy", "valid")]["max_eig_23a"] > 0
    for row in rows.values():
        assert row["z0_level"] > 1 and "x0_in_safe_set" in row["failed"] and not row["all_pass"]


def test_decay_bound_excludes_the_printed_gamma_for_xy_and_never_a_solved_design(case, design):
    setting = case.parse()
    at_100 = {g: decay_bound(case, setting, g, 100.0) for g in ("xy", "theta")}
    assert at_100["xy"]["excluded"] and at_100["xy"]["needed"] > 2 * at_100["xy"]["available"]
    assert not at_100["theta"]["excluded"]
    for g in ("xy", "theta"):  # the solved (certified) design at the default γ is not excluded
        assert not decay_bound(case, setting, g, design.scalars[f"gamma_{g}"])["excluded"]
    assert decay_bound(case, setting, "theta", 200.0)["excluded"]  # 3μ² grows as γ²


def test_thesis_form_is_judged_by_the_valid_lmis(case):
    d = case.design(case.parse({"form": "thesis", "gamma": 100.0, "delta_I": 0.0}))
    assert d.feasible and not d.certified
    assert set(d.failures()) == {f"{g}: valid (23a) at the printed-form point" for g in ("xy", "theta")}
    with pytest.raises(InfeasibleDesign):
        case.design(case.parse({"gamma": 100.0}))  # the printed γ leaves the valid form no solution


@pytest.mark.parametrize(
    "key, value",
    [
        ("v_max", 0.0),
        ("v_max", -1.0),
        ("omega_max", 0.0),
        ("x_max", 0.0),
        ("delta_I", 1.0),
        ("w_scale", -0.5),
        ("ref_omega", 0.0),
        ("ref_amp", 2.0),
        ("z0", (2.0, 0.0, 0.0)),
        ("z0", (0.0, 0.0, 3.5)),
        ("dt", 0.5),
    ],
)
def test_bad_input_is_named(case, key, value):
    with pytest.raises(InvalidInput, match=key):
        case.parse({key: value})


def test_reference_leaving_a_smaller_workspace_is_rejected(case):
    with pytest.raises(InvalidInput, match="outside the workspace"):
        case.parse({"x_max": 0.25})


def test_model_and_perturbation_reject_bad_values(model):
    with pytest.raises(InvalidInput, match="m1"):
        OmrModel(**dict(ch6.table1(), m1=0.0))
    with pytest.raises(InvalidInput, match="v_bound"):
        model.coriolis_bound(-1.0, 1.0)
    with pytest.raises(InvalidInput, match="delta_I"):
        OmrPlant(model, _refs(), (1, 1, 1), delta_I=-1.0)
    with pytest.raises(InvalidInput, match="references"):
        OmrPlant(model, [lambda t: 0.0] * 3, (1, 1, 1))
    with pytest.raises(InvalidInput, match="tau_max"):
        OmrPlant(model, _refs(), (1, 0, 1))
    np.testing.assert_allclose(OmrPerturbation(ch6.PERTURBATION.values()).bounds(), [2, 2, 3])
    with pytest.raises(InvalidInput, match="terms"):
        OmrPerturbation([(0.0, 1.0, 1.0, 0.0)] * 2)


def test_perturbation_and_references_are_the_printed_formulas():
    w = OmrPerturbation(ch6.PERTURBATION.values(), 1.3)
    rng = np.random.default_rng(4)
    for t in rng.uniform(0, 70, 30):
        expected = [1.3 * (b + a * math.sin(f * t + p)) for b, a, f, p in ch6.PERTURBATION.values()]
        np.testing.assert_allclose(w(t, (0.0,) * 9), expected, rtol=1e-15, atol=1e-15)
    times = np.concatenate([rng.uniform(0, 70, 200), [9.9, 10.0, 10.05, 30.0, 59.0, 60.0]])
    for ref in _refs():
        np.testing.assert_allclose([ref(t) for t in times], ref.values(times), rtol=0, atol=1e-14)
    constant = TanhSteps(0.25, 1.0, 0.0, steps=())
    assert constant(3.0) == 0.25 and constant.bound() == 0.25


def test_cli_design_and_simulate_json(capsys):
    assert main(["design", "omr", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["certified"] is True and "coriolis_bound" in {h["name"] for h in out["hypotheses"]}
    assert main(["simulate", "omr", "--set", "t_final=2", "--json"]) == 0
    sim = json.loads(capsys.readouterr().out)
    assert {"max_constraint", "max_abs_u", "u_max", "rms"} <= set(sim["metrics"])
    assert main(["design", "omr", "--set", "v_max=4"]) == 4  # solved, Coriolis hypothesis fails
    assert "coriolis_bound" in capsys.readouterr().out
    assert main(["design", "omr", "--set", "v_max=0"]) == 2
    assert "v_max" in capsys.readouterr().err


def test_figures_23_to_30(case):
    figs = case.figures({"t_final": 3.0})
    assert sorted(figs) == sorted(
        [
            "fig23_sets_x",
            "fig24_sets_theta",
            "fig25_controls_x",
            "fig26_controls_theta",
            "fig27_plane",
            "fig28_x",
            "fig29_y",
            "fig30_theta",
        ]
    )


def test_explore_panel_shows_the_certificate_state(case):
    from ccbook.views._panel import ExplorePanel

    panel = ExplorePanel(case, t_final=2.0)
    assert panel.state == "certified" and "Certified" in panel.status.value and "K_xy" in panel.status.value
    panel.controls["v_max"].widget.value = 4.0
    assert panel.state == "not certified" and "fails coriolis_bound" in panel.status.value
    with pytest.raises(InfeasibleDesign):
        case.explore_compute(case.parse({"t_final": 2.0, "gamma": 100.0}))
