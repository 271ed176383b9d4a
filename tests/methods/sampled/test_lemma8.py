"""Lemma 8 (ccbook.methods.sampled._lemma8): the hold h_min, (72) scaled or not, and the largest hold."""

import numpy as np
import pytest

from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.sampled._lemma8 import Lemma8Check
from ccbook.sim.plants import EtExamplePlant


def test_lemma8_fails_at_the_thesis_h_min_and_holds_at_the_default(example):
    _, params, chain = example
    l7 = chain["lemma7"]
    verts = chain["model"].vertex_systems()
    check = Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 4)
    held = check.solve(
        verts, l7.matrices["K"], l7.matrices["R"], h_min=0.05, kappa1=0.2, gamma2=3.0, w_max=0.3
    )
    assert held.certified and held.checks["(77)"].value <= 1 and held.scalars["t"] > 0
    failed = check.solve(
        verts, l7.matrices["K"], l7.matrices["R"], h_min=0.1, kappa1=0.2, gamma2=3.0, w_max=0.3
    )
    assert not failed.certified and failed.failures() == ["(72)"] and failed.scalars["t"] < 0


def test_scaled_solves_judge_alike_and_77_keeps_the_true_gamma2(example):
    _, _, chain = example
    K, R = chain["lemma7"].matrices["K"], chain["lemma7"].matrices["R"]
    verts = chain["model"].vertex_systems()
    check = Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 4)
    for h_min in (0.05, 0.1):
        plain, scaled = (
            check.solve(verts, K, R, h_min=h_min, kappa1=0.2, gamma2=3.0, w_max=0.3, scaled=s)
            for s in (False, True)
        )
        assert plain.checks["(72)"].passed == scaled.checks["(72)"].passed
        assert scaled.checks["(77)"].value == plain.checks["(77)"].value == 3.0 * 0.3**2 / 0.4
        assert scaled.params["gamma2"] == 3.0 and scaled.params["scale"] > 1.0 and "scale" not in plain.params


def test_the_largest_hold_brackets_the_verdicts_and_names_lemma_8(example):
    _, _, chain = example
    K, R = chain["lemma7"].matrices["K"], chain["lemma7"].matrices["R"]
    verts = chain["model"].vertex_systems()
    check = Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 4)
    opts = {"kappa1": 0.2, "gamma2": 3.0, "w_max": 0.3}
    h, solves = check.largest_hold(verts, K, R, h_lo=0.05, h_hi=0.2, tol=0.002, **opts)
    assert 0.05 <= h < 0.1 and solves >= 3
    assert check.solve(verts, K, R, h_min=h, **opts).checks["(72)"].passed
    assert not check.solve(verts, K, R, h_min=h + 0.002, **opts).checks["(72)"].passed
    with pytest.raises(InfeasibleDesign, match="Lemma 8"):
        check.largest_hold(verts, K, R, h_lo=0.1, h_hi=0.2, tol=0.002, **opts)


def test_bad_input():
    with pytest.raises(InvalidInput, match="form"):
        Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 4, form="other")
    check = Lemma8Check(EtExamplePlant.B, EtExamplePlant.D, 1)
    opts = {"h_min": 0.05, "kappa1": 0.2, "gamma2": 3.0, "w_max": 0.3, "scaled": True}
    with pytest.raises(InvalidInput, match="positive definite"):
        check.solve([EtExamplePlant.A0], [[-1.0, -1.0]], -np.eye(2), **opts)
