"""The compiled OMR loop (cases/omr/compiled.py) against the generic engine on the reference objects."""

import subprocess
import sys

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InvalidInput
from ccbook.limits import MAX_STEPS
from ccbook.sim.engine import simulate
from ccbook.sim.omr import OmrPerturbation
from ccbook.thesis import ch6

#: a thesis-form design the LMIs admit (the printed γ = 100, no damping uncertainty)
_FORMS = {"valid": {}, "thesis": {"form": "thesis", "gamma": 100.0, "delta_I": 0.0}}
_X0 = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.2, 0.0, 0.0)


@pytest.fixture(scope="module")
def case():
    return get_case("omr")


def _reference(case, design, params, x0=_X0):
    """The same run through the engine: OmrPlant, Decoupled IsmControllers, OmrPerturbation."""
    law = case.controller(design, params, params["controller"])
    return simulate(
        case.plant(params), law, x0, t_final=params["t_final"], dt=params["dt"],
        disturbance=case.disturbance(params),
    )  # fmt: skip


def _assert_same(fast, ref):
    assert fast.diverged == ref.diverged
    np.testing.assert_array_equal(fast.t, ref.t)
    np.testing.assert_array_equal(fast.updates, ref.updates)
    for a, b in ((fast.x, ref.x), (fast.u, ref.u), (fast.w, ref.w)):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.max(np.abs(b)))
    assert list(fast.signals) == list(ref.signals)
    for name, signal in ref.signals.items():
        np.testing.assert_allclose(fast.signals[name], signal, rtol=1e-9, atol=1e-9 * np.max(np.abs(signal)))


@pytest.mark.parametrize("form", sorted(_FORMS))
@pytest.mark.parametrize("mode", ["ism", "ism-continuous", "linear"])
def test_compiled_loop_agrees_with_the_engine(case, form, mode):
    params = case.parse(dict(_FORMS[form], controller=mode, t_final=3.0))
    design = case.design(params)
    assert design.form == form
    fast = case.run(design, params, controller=mode)
    ref = _reference(case, design, params)
    assert fast.x.shape == (3001, 9) and len(fast.signals) == 9
    assert np.max(np.abs(ref.signals["u_I[x]"])) > 0 or mode == "linear"  # the ISM part acts
    _assert_same(fast, ref)


def test_compiled_loop_agrees_from_another_start_and_step(case):
    params = case.parse({"controller": "ism-continuous", "t_final": 2.0, "dt": 2e-3, "w_scale": 1.5})
    design = case.design(params)
    x0 = (-0.5, 0.4, 0.01, 0.7, -0.3, 0.0, -1.0, 2.0, 0.02)
    _assert_same(
        case.run(design, params, x0, controller="ism-continuous"), _reference(case, design, params, x0)
    )


def test_without_signals_the_run_is_the_same(case):
    params = case.parse({"t_final": 1.0})
    design = case.design(params)
    loud = case.run(design, params)
    quiet = case.run(design, params, record=False)
    np.testing.assert_array_equal(loud.x, quiet.x)
    assert not quiet.signals and "s[theta]" in loud.signals


def test_a_disturbance_object_goes_through_the_engine(case):
    params = case.parse({"t_final": 1.0, "w_scale": 0.5})
    design = case.design(params)
    own = case.run(design, params)
    given = case.run(design, params, disturbance=OmrPerturbation(ch6.PERTURBATION.values(), 0.5))
    _assert_same(own, given)
    other = case.run(design, params, disturbance=OmrPerturbation(ch6.PERTURBATION.values(), 0.0))
    assert not np.allclose(other.x, own.x)  # the comparison above can tell runs apart


def test_divergence_stops_both_loops_at_the_same_sample(case):
    params = case.parse({"controller": "linear", "t_final": 5.0})
    design = case.design(params)
    x0 = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.2, 4e7, 0.0)  # θ̇ = 4e7: the Coriolis terms make Euler blow up
    fast = case.run(design, params, x0, controller="linear")
    ref = _reference(case, design, params, x0)
    assert fast.diverged and ref.diverged
    assert fast.x.shape[0] < 5001 and (fast.x.shape[0] - 2) % 64 == 0
    _assert_same(fast, ref)


def test_step_limit_is_checked_before_any_work(case):
    design = case.design(case.parse({"t_final": 1.0}))
    params = dict(case.parse({"t_final": 1.0}), t_final=2.0 * MAX_STEPS * 1e-3)  # past parse's own check
    with pytest.raises(InvalidInput, match="simulation steps 2,000,000"):
        case.run(design, params)
    with pytest.raises(InvalidInput, match="x0"):
        case.run(design, case.parse({"t_final": 1.0}), x0=(1.0, 0.0, 0.0))
    from ccbook.cases.omr.compiled import run_compiled

    p = case.parse({"t_final": 1.0})
    with pytest.raises(InvalidInput, match="laws"):
        run_compiled(
            case.plant(p), np.zeros((3, 9)), _X0, t_final=1.0, dt=1e-3, disturbance=case.disturbance(p)
        )


def test_importing_the_package_does_not_import_numba():
    code = "import sys, ccbook, ccbook.cases; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
