"""Parametric Lemma 11 (Theorem 4, valid form): a v_max move re-solves one compiled problem."""

import math

import numpy as np
import pytest

from ccbook import get_case
from ccbook.core.sets import Polytope
from ccbook.errors import InvalidInput
from ccbook.methods.ism._aem import AemOptions, AemProblem
from ccbook.methods.ism._lemma11 import Lemma11Problem, error_polytope, umr_lpv
from ccbook.methods.ism._theorem4 import Theorem4Problem, budget, reference_data
from ccbook.sim._unicycle import B


def _lemma_inputs(case, p):
    """The model, faces and scale Theorem4Problem.solve builds for ``p`` (valid form)."""
    data = reference_data(
        case.reference(p),
        p["x_bounds"],
        p["y_bounds"],
        v_max=p["v_max"],
        omega_max=p["omega_max"],
        t_final=p["t_final"],
    )
    *_, radius = budget(p, data)
    e1_bar = min(radius / math.sqrt(3), p["e1_cap"])
    model = umr_lpv((data["v_min"], data["v_max"]), p["omega_max"], p["d_max"], e1_bar=e1_bar)
    polytope = error_polytope(data["margin"] / math.sqrt(2), e1_bar, radius / math.sqrt(3))
    return model, polytope, radius / math.sqrt(3)


def test_v_max_moves_re_solve_one_compiled_problem_with_a_fresh_problems_design():
    case = get_case("umr-lemniscate")
    base = case.parse({})
    shared = Theorem4Problem(case.reference(base), "valid")
    programs, scales = set(), set()
    for v_max in (0.65, 0.8, 1.0, 1.15):
        setting = dict(base, v_max=v_max)
        p, e0 = case._inputs(setting, "valid"), case.initial_error(setting)
        design = shared.solve(p, e0)
        assert len(shared._cache) == 1
        [kept] = [shared._cache.peek(key) for key in shared._cache]
        programs.add(id(kept.aem.program))
        model, polytope, scale = _lemma_inputs(case, p)
        scales.add(scale)
        fresh = Lemma11Problem(model, polytope, scale=scale).solve(design.matrices["u0max"], p["gamma"])
        for name in ("X1", "X2", "R", "K", "G0"):
            x, y = fresh.matrices[name], design.matrices[name]
            assert np.abs(x - y).max() <= 1e-6 * np.abs(x).max(), (v_max, name)
        assert {k: c.passed for k, c in fresh.checks.items()} == {
            k: design.checks[k].passed for k in fresh.checks
        }
    assert len(programs) == 1 and len(scales) == 4  # the faces moved, the compiled problem stayed


def test_rebind_keeps_the_structure():
    model = umr_lpv((0.1, 0.3), 3.0, 0.03, e1_bar=1.0)
    vertices = [model.A0 + Aj for Aj in model.vertices]
    box = error_polytope(0.5, 1.0, 0.4)
    options = AemOptions("valid", through_z0=False, parametric=True)
    aem = AemProblem(vertices, B, box, F=np.zeros((3, 1)), options=options)
    moved = aem.rebind(vertices, error_polytope(0.7, 0.9, 0.6))
    assert moved.program is aem.program and moved.values([1.0, 1.0], 0.3, 1.0)["faces"][0] == pytest.approx(
        1 / 0.6**2
    )
    with pytest.raises(InvalidInput, match="coordinates"):
        aem.rebind(vertices, error_polytope(0.5))  # four faces, not six
    with pytest.raises(InvalidInput, match="must be 4"):
        aem.rebind(vertices[:2], box)
    with pytest.raises(InvalidInput, match="one coordinate"):
        AemProblem(vertices, B, Polytope(np.array([[1.0, 1.0, 0.0]])), options=options)
    with pytest.raises(InvalidInput, match="parametric=True"):
        AemProblem(vertices, B, box, options=AemOptions(through_z0=False)).rebind(vertices, box)
