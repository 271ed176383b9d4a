"""The chapter-3 method: sliding variable, gain, the LMIs of Lemma 5, the splits of u_max."""

import numpy as np
import pytest

from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.ism._aem import AemOptions, AemProblem
from ccbook.methods.ism._law import IsmGain, extended_system, projector, require_nonsingular, sliding_matrix
from ccbook.methods.ism._theorem1 import Theorem1Problem
from ccbook.thesis.ch3 import PENDULUM as THESIS

C_P = 1.0 * 9.815 * 0.707 / (2 * 0.5)
A = np.array([[0.0, 1.0], [-C_P, 0.0]])
B = np.array([[0.0], [2.0]])
C = np.array([[1.0, 0.0]])
BOX = Polytope.box([10 * np.pi / 45, 10 * np.pi / 35, 2.5])
E = np.array([[0.0], [1.0], [0.0]])
FU = np.array([[1.0, 0.0, 0.0]])
Z0 = np.array([-15 * np.pi / 180, 12 * np.pi / 45, 0.0])
R_REF = np.pi / 18


@pytest.fixture(scope="module")
def valid():
    return Theorem1Problem(A, B, C, polytope=BOX, uncertainty=(E, FU), form="valid")


def test_extended_system_and_projector():
    Abar, Bbar, F = extended_system(A, B, C)
    assert Abar.shape == (3, 3) and np.allclose(Abar[2, :2], -C) and F[2, 0] == 1
    for kind in ("transpose", "pinv"):
        G = sliding_matrix(Bbar, kind)
        Gamma = projector(Bbar, G)
        assert np.allclose(Gamma @ Bbar, 0) and np.allclose(Gamma @ Gamma, Gamma)
        assert np.allclose(Gamma @ E, 0)  # the pendulum's uncertainty is matched: Γ Δ̄ = 0
    assert np.allclose(sliding_matrix(Bbar, "pinv"), sliding_matrix(Bbar, "transpose") / 4)
    with pytest.raises(InvalidInput, match="singular"):
        require_nonsingular(np.array([[1.0, 0.0, 0.0]]), Bbar)
    with pytest.raises(InvalidInput, match="transpose"):
        sliding_matrix(Bbar, "random")


def test_gain_peak_over_the_safe_set(rng):
    Abar, Bbar, _ = extended_system(A, B, C)
    gain = IsmGain.from_bounds(0.1, 4.0, 0.1734, G=sliding_matrix(Bbar), Bbar=Bbar)
    R = THESIS["R"]
    sampled = gain.rho(Ellipsoid(R).sample_boundary(rng, 20000)).max()
    assert gain.peak(R, "max") < sampled <= gain.peak(R, "min") + 1e-12  # λ_max is the wrong end
    assert gain.peak(R, "min") == pytest.approx(sampled, rel=1e-3)
    for bad, name in ((0.0, "alpha"), (-1.0, "w_bar"), (-0.1, "delta_bar")):
        kwargs = {"alpha": 0.1, "w_bar": 4.0, "delta_bar": 0.1734, name: bad}
        with pytest.raises(InvalidInput, match=name):
            IsmGain.from_bounds(
                kwargs["alpha"], kwargs["w_bar"], kwargs["delta_bar"], G=sliding_matrix(Bbar), Bbar=Bbar
            )


def test_printed_u_Imax_is_rho_at_z0_not_algorithm_output():
    Abar, Bbar, _ = extended_system(A, B, C)
    G = sliding_matrix(Bbar)
    rho_z0 = IsmGain.from_bounds(0.1, 4.0, 0.1734, G=G, Bbar=Bbar).rho(Z0)
    assert rho_z0 == pytest.approx(THESIS["u_Imax"], abs=5e-5)
    sequence = 6.0 * (1 - 0.2) ** np.arange(30)
    assert np.min(np.abs(sequence - THESIS["u_Imax"])) > 0.3


def test_valid_design_is_certified(valid):
    d = valid.solve(6.0, 2.19, 0.1734, r=R_REF, alpha=0.1, gamma=50.0, z0=Z0)
    assert d.certified, d.failures()
    assert d.scalars["u_Imax"] + d.scalars["u0max"] <= 6.0 + 1e-12
    assert d.checks["(20)"].value <= d.scalars["u_Imax"]
    assert d.matrices["K"].shape == (1, 3)
    assert np.max(np.linalg.eigvals(valid.Abar + valid.Bbar @ d.matrices["K"]).real) < 0


def test_printed_numbers_satisfy_the_printed_form_only():
    X1, X2 = np.linalg.inv(THESIS["R"]), np.linalg.inv(THESIS["P"])
    Y = THESIS["K"] @ X1
    out = {}
    for form in ("thesis", "valid"):
        aem = Theorem1Problem(A, B, C, polytope=BOX, uncertainty=(E, FU), form=form, through_z0=False).aem
        margins, _ = aem.check_printed(
            X1,
            X2,
            Y,
            delta=THESIS["delta"],
            u0max=THESIS["u0max"],
            gamma=THESIS["gamma"],
            r=R_REF,
            dbar=0.1734,
        )
        out[form] = margins["(23a)"]
    assert out["thesis"].passed and not out["valid"].passed and out["valid"].max_eig > 0.5
    assert Ellipsoid(THESIS["R"]).level(Z0) == pytest.approx(1.93, abs=0.01)  # z(0) outside the printed ℰ(R)


def test_young_bound_covers_every_unmatched_uncertainty(rng):
    """With Δ̄ = [I 0; 0 0] (not matched), the valid LMI holds for every ‖Δ‖ ≤ δ̄ at the solution."""
    Eu, Fu = np.vstack([np.eye(2), np.zeros((1, 2))]), np.hstack([np.eye(2), np.zeros((2, 1))])
    des = Theorem1Problem(A, B, C, polytope=BOX, uncertainty=(Eu, Fu), form="valid", through_z0=False)
    dbar = 0.3
    d = des.solve(6.0, 1.0, dbar, r=R_REF, alpha=0.1, gamma=10.0)
    X1, X2, K, G0 = (d.matrices[k] for k in ("X1", "X2", "K", "G0"))
    Y, Z, S, gam = K @ X1, G0 @ X1, d.scalars["delta"], 10.0
    for _ in range(200):
        D = rng.normal(size=(2, 2))
        D *= dbar * rng.uniform(0.5, 1.0) / np.linalg.norm(D, 2)
        Acl = des.Abar + des.Gamma @ Eu @ D @ Fu
        psi = Acl @ X1 + X1 @ Acl.T + des.Bbar @ Y + (des.Bbar @ Y).T + gam * X1 @ np.linalg.solve(X2, X1)
        c = des.Bbar * S - Y.T + Z.T
        M = np.block(
            [
                [psi, c, des.F],
                [c.T, -2 * S * np.eye(1), np.zeros((1, 1))],
                [des.F.T, np.zeros((1, 1)), -gam * np.eye(1)],
            ]
        )
        assert np.max(np.linalg.eigvalsh(M)) < 0


def test_two_stage_keeps_the_safe_set_and_shrinks_the_gains():
    one = Theorem1Problem(A, B, C, polytope=BOX, uncertainty=(E, FU), two_stage=False).solve(
        6.0, 2.19, 0.1734, r=R_REF, alpha=0.1, gamma=50.0, z0=Z0
    )
    two = Theorem1Problem(A, B, C, polytope=BOX, uncertainty=(E, FU), two_stage=True).solve(
        6.0, 2.19, 0.1734, r=R_REF, alpha=0.1, gamma=50.0, z0=Z0
    )
    assert two.certified
    assert two.scalars["log_det_X1"] >= one.scalars["log_det_X1"] - 1e-3 - 1e-6

    def norm(d):
        return np.linalg.norm(d.matrices["K"] @ d.matrices["X1"]) + np.linalg.norm(
            d.matrices["G0"] @ d.matrices["X1"]
        )

    assert norm(two) <= norm(one) + 1e-6


@pytest.mark.parametrize("split", ["corrected", "algorithm", "algorithm-corrected", "fixed"])
def test_every_split_meets_the_budget(valid, split):
    d = valid.solve(
        6.0, 2.19, 0.1734, r=R_REF, alpha=0.1, gamma=50.0, z0=Z0, split=split, u_Imax=THESIS["u_Imax"]
    )
    assert d.checks["budget"].passed
    if split == "algorithm":
        k = np.log(d.scalars["u_Imax"] / 6.0) / np.log(0.8)
        assert abs(k - round(k)) < 1e-9  # an element of u_max (1 - ν)^k
    if split in ("corrected", "algorithm-corrected"):
        assert d.checks["(20)"].passed


def test_infeasible_and_bad_settings(valid):
    with pytest.raises(InfeasibleDesign, match="exceeds u_max") as info:
        valid.solve(2.0, 2.19, 0.1734, r=R_REF, alpha=0.1, gamma=50.0, z0=Z0)
    assert "hint" in str(info.value)
    for kwargs, name in (
        ({"u_max": 0.0}, "u_max"),
        ({"w_bar": -1.0}, "w_bar"),
        ({"delta_bar": -0.1}, "delta_bar"),
        ({"r": 0.8}, "r"),
        ({"u_max": np.nan}, "u_max"),
        ({"gamma": 0.0}, "gamma"),
    ):
        args = {"u_max": 6.0, "w_bar": 2.19, "delta_bar": 0.1734, "r": R_REF, "alpha": 0.1, "gamma": 50.0}
        args.update(kwargs)
        with pytest.raises(InvalidInput, match=name):
            valid.solve(**args, z0=Z0)
    with pytest.raises(InvalidInput, match="not controllable"):
        Theorem1Problem(A, np.zeros((2, 1)), C, polytope=BOX)
    with pytest.raises(InvalidInput, match="form"):
        AemProblem([np.eye(3)], np.ones((3, 1)), BOX, options=AemOptions(form="other"))
