"""The saturation design of Lemma 3: re-checked LMIs and a certificate tested by simulation."""

import numpy as np
import pytest

from ccbook.cases.saturation_demo import A, B
from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods._saturation import SaturationProblem
from ccbook.sim._controllers import SaturatedLinear, dead_zone
from ccbook.sim._engine import simulate
from ccbook.sim.plants import LinearPlant

BOX = Polytope.box([2.0, 2.0])


@pytest.fixture(scope="module")
def designer():
    return SaturationProblem(A, B, BOX)


@pytest.mark.parametrize("u_max", [0.7, 1.0, 2.0])
def test_design_is_certified_and_its_numbers_agree(designer, u_max):
    d = designer.solve(u_max, [0.5, 0.0])
    assert d.certified, d.failures()
    R, K, G0, W = (d.matrices[k] for k in ("R", "K", "G0", "W"))
    np.testing.assert_allclose(R @ W, np.eye(2), atol=1e-9)
    # the decrease LMI re-derived here in the original coordinates: He{R(A+BK)}, RB - (K-G0)^T Delta
    Delta = d.matrices["Delta"]
    M = np.block(
        [
            [R @ (A + B @ K) + (R @ (A + B @ K)).T, R @ B - (K - G0).T @ Delta],
            [(R @ B - (K - G0).T @ Delta).T, -2 * Delta],
        ]
    )
    assert np.max(np.linalg.eigvalsh(M)) < 0
    assert BOX.contains_ellipsoid(Ellipsoid(R))
    assert np.sqrt(G0 @ W @ G0.T)[0, 0] <= u_max * (1 + 1e-9)
    assert d.checks["x0_in_safe_set"].value <= 1.0


def test_certificate_by_simulation_from_the_boundary(designer):
    u_max = 1.0
    d = designer.solve(u_max, [0.5, 0.0])
    R, K = d.matrices["R"], d.matrices["K"]
    safe = Ellipsoid(R)
    plant = LinearPlant(A, B, u_max=u_max)
    law = SaturatedLinear(K, u_max)
    saturated_somewhere = False
    for x0 in safe.boundary(33)[:-1]:
        traj = simulate(plant, law, x0, t_final=15.0, dt=1e-3)
        lev = safe.level(traj.x)
        assert np.max(lev) <= 1.0 + 1e-6  # stays in the safe set (Euler, from its boundary)
        assert np.all(np.diff(lev) <= 1e-9)  # V = x'Rx never increases
        assert np.all(BOX.contains(traj.x))
        assert np.max(np.abs(traj.u)) <= u_max
        assert np.linalg.norm(traj.x[-1]) < 1e-3
        saturated_somewhere |= bool(np.any(np.abs(K @ traj.x.T) > u_max))
    assert saturated_somewhere  # the certificate covers states where the input saturates


def test_sector_inequality_holds_along_runs(designer):
    d = designer.solve(1.0, [0.5, 0.0])
    K, G0, Delta = d.matrices["K"], d.matrices["G0"], d.matrices["Delta"]
    x = Ellipsoid(d.matrices["R"]).sample_boundary(np.random.default_rng(3), 2000) * 0.999
    phi = dead_zone(x @ K.T, 1.0)
    assert np.all(np.sum(phi @ Delta * (phi + x @ (K - G0).T), axis=1) <= 1e-12)


def test_small_u_max_is_infeasible_with_a_hint(designer):
    with pytest.raises(InfeasibleDesign) as info:
        designer.solve(0.3, [0.5, 0.0])
    msg = str(info.value)
    assert "saturation-demo" in msg and "u_max" in msg and "hint" in msg
    assert info.value.params["u_max"] == [0.3]
    d = designer.solve(1.0, [0.5, 0.0])  # the compiled problem still works afterwards
    assert d.certified


def test_resolve_does_not_rebuild(designer):
    problem = designer.program.problem
    designer.solve(1.0, [0.5, 0.0])
    designer.solve(1.3, [0.2, 0.1])
    assert designer.program.problem is problem


def test_bad_input():
    with pytest.raises(InvalidInput, match="not controllable"):
        SaturationProblem(np.diag([1.0, 2.0]), [[1.0], [0.0]], None)
    with pytest.raises(InvalidInput, match="B"):
        SaturationProblem(A, np.ones((3, 1)))
    d = SaturationProblem(A, B, BOX)
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(InvalidInput, match="u_max"):
            d.solve(bad, [0.5, 0.0])
    with pytest.raises(InvalidInput, match="x0"):
        d.solve(1.0, [0.5, 0.0, 1.0])
    with pytest.raises(InvalidInput, match="x0"):
        d.solve(1.0)
    with pytest.raises(InvalidInput, match="polytope"):
        SaturationProblem(A, B, Polytope.box([1.0, 1.0, 1.0]))
