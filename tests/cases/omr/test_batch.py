"""The falsification hook of case omr: the product of the design's ellipsoids, the plant at ±δ_I, w at w̄."""

import numpy as np
import pytest

from ccbook.cli import main
from ccbook.loops._model import BatchModel
from ccbook.studies.falsification import falsify


def _levels(design, X):
    """z_jᵀ R_j z_j of each block, by numpy from the design's matrices, shape (runs, 3)."""
    out = []
    for j, group in enumerate(("xy", "xy", "theta")):
        Z = X[:, 3 * j : 3 * j + 3]
        out.append(np.einsum("ij,jk,ik->i", Z, design.matrices[f"R_{group}"], Z))
    return np.column_stack(out)


def test_the_monitor_levels_are_the_designs_sets(case, design):
    params = case.parse({"t_final": 1.0})
    model = case.falsify_model(params, design)
    assert isinstance(model, BatchModel) and model.n == 9 and model.q == 3
    rng = np.random.default_rng(7)
    X = rng.normal(scale=0.5, size=(200, 9)) * np.array([1, 2, 1, 1, 2, 1, 1, 4, 1])
    levels = _levels(design, X)
    np.testing.assert_allclose(model.level(X), levels.max(axis=1), rtol=1e-12)
    assert np.any(levels.argmax(axis=1) == 2) and np.any(levels.argmax(axis=1) < 2)  # each block can lead
    np.testing.assert_allclose(model.constraint(X), case.constraints(params).max_constraint(X), rtol=1e-12)
    starts = model.starts(rng, 60)  # the product's boundary: one block on its ellipsoid, the others inside
    np.testing.assert_allclose(model.level(starts), 1.0, rtol=1e-12)
    assert np.all(_levels(design, starts) <= 1.0 + 1e-12)
    assert model.level(model.x0[None])[0] == pytest.approx(_levels(design, model.x0[None]).max())


def test_the_plants_disturbance_and_law_of_the_hook(case, design):
    params = case.parse({"t_final": 1.0, "delta_I": 0.04, "w_bar_xy": 1.5})
    model = case.falsify_model(params, design)
    assert [p.delta_I for p in model.plants] == [-0.04, 0.04] and model.thetas == ((-0.04,), (0.04,))
    np.testing.assert_array_equal(model.w_bound, [1.5, 1.5, params["w_bar_theta"]])
    t = np.array([0.0, 20.0])
    own = case.references(params)[0].values(t)
    np.testing.assert_array_equal(model.plants[0].references[0].values(t), own)
    law = model.law(5e-4)
    assert law.p == 3 and all(part.dt == 5e-4 for part in law.controllers)
    # the greedy signs raise the level of the block each w_j enters: sign of (R_j z_j)_2, ẋ's row
    R = design.matrices["R_xy"]
    z = np.array([0.3, -0.2, 0.1, 0, 0, 0, 0, 0, 0])
    g = np.empty(3)
    type(model.monitor).greedy(model.monitor, 0.0, z, np.zeros(0), g)
    assert g[0] == np.sign(R[1] @ z[:3]) and g[1] == g[2] == 0.0


def test_falsify_finds_no_violation_of_the_certified_design(case, design):
    report = falsify(case, runs=9, setting={"t_final": 1.0}, design=design)
    assert report["certified"] and report["runs"] == 9
    assert sum(report["violations"].values()) == 0


def test_falsify_finds_the_input_excess_of_an_uncertified_setting(case):
    """With v_max = v_c = 6, ω_max = 20 the gain (19) exceeds τ_Imax: (20) fails and |τ| > τ_max occurs."""
    setting = {"t_final": 0.5, "v_max": 6.0, "omega_max": 20.0, "v_c": 6.0}
    report = falsify(case, runs=9, setting=setting)
    assert not report["certified"] and "xy: (20)" in report["failed_hypotheses"]
    assert report["violations"]["input"] > 0
    assert report["engine"]["worst"]["input"]["excess"] > 0.05


def test_cli_falsify(capsys):
    import json

    assert main(["falsify", "omr", "--runs", "3", "--set", "t_final=0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["case"] == "omr" and out["certified"] is True
