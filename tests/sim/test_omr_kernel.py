"""The compiled OMR right-hand side (sim/omr_kernel.py) against OmrPlant, TanhSteps, OmrPerturbation."""

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.sim.omr import OmrModel, OmrPerturbation, OmrPlant, TanhSteps
from ccbook.sim.omr_kernel import omr_rhs, perturbation, plant_arrays, reference
from ccbook.thesis import ch6


@pytest.fixture(scope="module")
def plant():
    refs = [TanhSteps(0.3, 20.0, 200.0, steps=ch6.REFERENCE["steps"][a]) for a in ("x", "y", "theta")]
    return OmrPlant(OmrModel(**ch6.table1()), refs, (314.0, 314.0, 48.0), delta_I=0.07)


def test_rhs_references_and_perturbation_are_the_reference_bit_for_bit(plant):
    w_fun = OmrPerturbation(ch6.PERTURBATION.values(), 1.3)
    arrays = plant_arrays(plant, w_fun)
    rng = np.random.default_rng(4)
    out, w = np.empty(9), np.empty(3)
    times = np.concatenate([rng.uniform(0, 70, 300), [9.0, 10.0, 10.0 + 1.1, 60.0 - 1.1]])  # near the steps
    for t in times:
        z, u = rng.uniform(-3, 3, 9), rng.uniform(-400, 400, 3)
        perturbation(t, arrays.w_terms, arrays.w_scale, w)
        assert tuple(w) == w_fun(t, tuple(z))
        omr_rhs(t, z, u, w, arrays.coef, arrays.ref, arrays.ref_terms, out)
        assert tuple(out) == plant(t, tuple(z), tuple(u), tuple(w))
        for j, ref in enumerate(plant.references):
            assert reference(t, j, arrays.ref, arrays.ref_terms) == ref(t)


def test_only_the_case_objects_can_be_packed(plant):
    w_fun = OmrPerturbation(ch6.PERTURBATION.values())
    other = OmrPlant(plant.model, [lambda t: 0.0] * 3, plant.tau_max)
    with pytest.raises(InvalidInput, match="references"):
        plant_arrays(other, w_fun)
    with pytest.raises(InvalidInput, match="disturbance"):
        plant_arrays(plant, lambda t, x: (0.0, 0.0, 0.0))
