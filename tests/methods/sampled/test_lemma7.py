"""Lemma 7 (ccbook.methods.sampled._lemma7): the valid vertex form, the printed shift form, checks and bad
input."""

import numpy as np
import pytest

from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.methods.sampled._lemma7 import Lemma7Problem
from ccbook.sim._controllers import SaturatedLinear
from ccbook.sim._disturbances import WorstCase
from ccbook.sim._engine import simulate
from ccbook.sim.plants import EtExamplePlant, et_example_lpv

A0, B, D = EtExamplePlant.A0, EtExamplePlant.B, EtExamplePlant.D
BOX = Polytope.box([2.0, 1.0])
X0 = (-1.2, 0.45)
SCHED = (1.3, 0.65)


@pytest.fixture(scope="module")
def valid():
    designer = Lemma7Problem(A0, B, D, polytope=BOX, vertices=4)
    verts = et_example_lpv(SCHED).vertex_systems()
    return (
        designer,
        verts,
        designer.solve(verts, 2.0, 0.3, gamma=0.3, delta=0.4486, p_ratio=1.5, x_bar=SCHED, x0=X0),
    )


def test_valid_design_is_rechecked_and_meets_its_set_checks(valid):
    _, _, design = valid
    # every set check passes except the unsaturated hold Lemma 8 needs (|Kx| ≤ u_max is not imposed here)
    assert design.feasible and design.form == "valid" and design.failures() == ["hold_unsaturated"]
    assert {f"(70a)[{j}]" for j in range(4)} <= set(design.margins)
    assert all(m.max_eig <= m.bound for m in design.margins.values())
    R, P = design.matrices["R"], design.matrices["P"]
    np.testing.assert_allclose(P, 1.5 * R)
    assert design.matrices["K"].shape == (1, 2)
    assert Ellipsoid(R).level(np.array(X0)) <= 1 + 1e-9
    assert BOX.contains_ellipsoid(Ellipsoid(R), tol=1e-9)


def test_resolving_with_new_parameters_changes_the_design(valid):
    """ℰ(R) fills the box of the LPV description through x0: a larger box re-solves to a larger ℰ(R)."""
    designer, _, design = valid
    wider = (1.36, 0.68)
    other = designer.solve(
        et_example_lpv(wider).vertex_systems(),
        2.0,
        0.25,
        gamma=0.3,
        delta=0.4486,
        p_ratio=1.5,
        x_bar=wider,
        x0=X0,
    )
    assert other.feasible and set(other.failures()) <= {"hold_unsaturated"}
    assert other.scalars["volume"] > design.scalars["volume"]


def test_certificate_by_simulation_from_the_boundary_with_worst_case_w(valid):
    """u = σ(Kx) continuous: ℰ(R) invariant, ℰ(P) attractive, |w| ≤ w_max pushing xᵀRx up."""
    _, _, design = valid
    R, P, K = (design.matrices[k] for k in ("R", "P", "K"))
    safe = Ellipsoid(R)
    for x0 in safe.boundary(9)[:-1]:
        run = simulate(
            EtExamplePlant(),
            SaturatedLinear(K, 2.0),
            x0,
            t_final=8.0,
            dt=1e-3,
            disturbance=WorstCase(D.T @ R, 0.3),
        )
        assert safe.level(run.x).max() <= 1.0 + 1e-6
        assert np.all(BOX.contains(run.x)) and np.abs(run.u).max() <= 2.0
        assert Ellipsoid(P).level(run.x[-1000:]).max() <= 1.0


def test_thesis_data_are_infeasible_in_the_valid_form():
    designer = Lemma7Problem(A0, B, D, polytope=BOX, vertices=4)
    verts = et_example_lpv((2.0, 1.0)).vertex_systems()
    with pytest.raises(InfeasibleDesign, match="Lemma 7"):
        designer.solve(verts, 2.0, 0.4, gamma=0.2, delta=0.4486, p_ratio=2.0, x_bar=(2.0, 1.0), x0=X0)


def test_printed_shift_form_with_the_defined_a_max_is_infeasible_through_x0():
    designer = Lemma7Problem(A0, B, D, polytope=BOX, vertices=1, form="thesis")
    a_max = et_example_lpv((2.0, 1.0)).a_max()
    assert a_max == pytest.approx(2.0)
    with pytest.raises(InfeasibleDesign, match="Lemma 7"):
        designer.solve(
            [A0 + a_max * np.eye(2)], 2.0, 0.4, gamma=0.2, delta=0.4486, p_ratio=2.0, x_bar=(2.0, 1.0), x0=X0
        )


@pytest.mark.parametrize(
    "make, argument",
    [
        (lambda: Lemma7Problem(np.array([[-1.0, -1.0], [0.0, -1.0]]), B, D, polytope=BOX, vertices=4), "A0"),
        (
            lambda: Lemma7Problem(
                np.array([[-1.0, 0.0], [0.0, -1.0]]),
                np.array([[0.0], [1.0]]) * 0,
                D,
                polytope=BOX,
                vertices=4,
            ),
            "(A0, B)",
        ),
        (lambda: Lemma7Problem(A0, B, D, polytope=Polytope.box([1.0, 1.0, 1.0]), vertices=4), "polytope"),
        (lambda: Lemma7Problem(A0, B, D, polytope=BOX, vertices=4, form="printed"), "form"),
    ],
)
def test_bad_construction(make, argument):
    with pytest.raises(InvalidInput) as info:
        make()
    assert info.value.argument == argument


@pytest.mark.parametrize(
    "change, argument",
    [
        ({"w_max": -0.1}, "w_max"),
        ({"w_max": float("nan")}, "w_max"),
        ({"u_max": 0.0}, "u_max"),
        ({"gamma": 0.0}, "gamma"),
        ({"p_ratio": 1.0}, "p_ratio"),
        ({"vertices": np.zeros((3, 2, 2))}, "vertices"),
        ({"x0": (1.0, 2.0, 3.0)}, "x0"),
    ],
)
def test_bad_solve_arguments(valid, change, argument):
    designer, verts, _ = valid
    args = dict(
        vertices=verts, u_max=2.0, w_max=0.3, gamma=0.3, delta=0.4486, p_ratio=1.5, x_bar=SCHED, x0=X0
    )
    args.update(change)
    with pytest.raises(InvalidInput) as info:
        designer.solve(**args)
    assert info.value.argument == argument


def test_the_input_bound_lmi_keeps_the_hold_unsaturated():
    designer = Lemma7Problem(A0, B, D, polytope=Polytope.box((2.0, 1.0)), vertices=4, input_bound=True)
    box = (1.4, 0.7)
    design = designer.solve(
        et_example_lpv(box).vertex_systems(), 4.0, 0.1, gamma=0.1, delta=0.4486, p_ratio=1.5, x_bar=box, x0=X0
    )
    assert design.certified and design.checks["hold_unsaturated"].value <= 1.0
    assert "|Kx| ≤ u_max" in design.margins
