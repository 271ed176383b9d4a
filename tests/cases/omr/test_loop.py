"""The OMR closed loop: case.run goes through ccbook.loops.simulate, compiled, and equals the plain engine."""

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.limits import MAX_STEPS
from ccbook.loops import compiled_path
from ccbook.sim import _engine as engine
from ccbook.sim.plants._omr_signals import OmrPerturbation
from ccbook.thesis import ch6

#: a thesis-form design the LMIs admit (the printed γ = 100, no damping uncertainty)
_FORMS = {"valid": {}, "thesis": {"form": "thesis", "gamma": 100.0, "delta_I": 0.0}}
_X0 = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.2, 0.0, 0.0)


def _engine(case, design, params, x0=_X0, disturbance=None):
    """The same objects stepped one call at a time by the plain-Python engine."""
    law = case.controller(design, params, params["controller"])
    w = case.disturbance(params) if disturbance is None else disturbance
    return engine.simulate(
        case.plant(params), law, x0, t_final=params["t_final"], dt=params["dt"], disturbance=w
    )


def _assert_same(fast, ref):
    assert fast.diverged == ref.diverged
    np.testing.assert_array_equal(fast.t, ref.t)
    np.testing.assert_array_equal(fast.updates, ref.updates)
    for a, b in ((fast.x, ref.x), (fast.u, ref.u), (fast.w, ref.w)):
        np.testing.assert_array_equal(a, b)
    assert list(fast.signals) == list(ref.signals)
    for name, signal in ref.signals.items():
        np.testing.assert_array_equal(fast.signals[name], signal)


def test_the_case_objects_take_the_compiled_path(case):
    params = case.parse({"t_final": 1.0})
    design = case.design(params)
    law = case.controller(design, params)
    assert compiled_path(case.plant(params), law, case.disturbance(params))
    assert law.p == 3 and law.state_size == 9
    assert law.signal_names == tuple(f"{k}[{a}]" for a in ("x", "y", "theta") for k in ("s", "u_0", "u_I"))


@pytest.mark.parametrize("form", sorted(_FORMS))
@pytest.mark.parametrize("mode", ["ism", "ism-continuous", "linear"])
def test_compiled_run_equals_the_engine_on_the_same_objects(case, form, mode):
    params = case.parse(dict(_FORMS[form], controller=mode, t_final=1.5))
    design = case.design(params)
    assert design.form == form
    fast = case.run(design, params, controller=mode)
    ref = _engine(case, design, params)
    assert fast.x.shape == (1501, 9) and len(fast.signals) == 9
    assert np.max(np.abs(ref.signals["u_I[x]"])) > 0 or mode == "linear"  # the ISM part acts
    _assert_same(fast, ref)


def test_compiled_run_equals_the_engine_from_another_start_and_step(case):
    params = case.parse({"controller": "ism-continuous", "t_final": 1.0, "dt": 2e-3, "w_scale": 1.5})
    design = case.design(params)
    x0 = (-0.5, 0.4, 0.01, 0.7, -0.3, 0.0, -1.0, 2.0, 0.02)
    fast = case.run(design, params, x0, controller="ism-continuous")
    _assert_same(fast, _engine(case, design, params, x0))


def test_a_law_object_and_a_disturbance_object_give_the_same_run(case):
    params = case.parse({"t_final": 1.0, "w_scale": 0.5})
    design = case.design(params)
    own = case.run(design, params)
    law = case.controller(design, params, "ism")
    half = OmrPerturbation(ch6.PERTURBATION.values(), 0.5)
    given = case.run(design, params, controller=law, disturbance=half)
    _assert_same(own, given)
    other = case.run(design, params, disturbance=OmrPerturbation(ch6.PERTURBATION.values(), 0.0))
    assert not np.allclose(other.x, own.x)  # the comparison above can tell runs apart


def test_a_disturbance_of_the_readers_own_runs_through_the_engine(case):
    params = case.parse({"t_final": 0.5})
    design = case.design(params)
    kernel_w = case.disturbance(params)

    def plain(t, x):  # the same perturbation, as a plain callable: no kernel
        return kernel_w(t, x)

    assert not compiled_path(case.plant(params), case.controller(design, params), plain)
    _assert_same(case.run(design, params, disturbance=plain), case.run(design, params))


def test_divergence_stops_both_loops_at_the_same_sample(case):
    params = case.parse({"controller": "linear", "t_final": 5.0})
    design = case.design(params)
    x0 = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.2, 4e7, 0.0)  # θ̇ = 4e7: the Coriolis terms make Euler blow up
    fast = case.run(design, params, x0, controller="linear")
    ref = _engine(case, design, params, x0)
    assert fast.diverged and ref.diverged
    assert fast.x.shape[0] < 5001 and (fast.x.shape[0] - 2) % 64 == 0
    _assert_same(fast, ref)


def test_step_limit_and_a_bad_start_are_checked_before_any_work(case):
    design = case.design(case.parse({"t_final": 1.0}))
    params = dict(case.parse({"t_final": 1.0}), t_final=2.0 * MAX_STEPS * 1e-3)  # past parse's own check
    with pytest.raises(InvalidInput, match="simulation steps 2,000,000"):
        case.run(design, params)
    with pytest.raises(InvalidInput, match="x0"):
        case.run(design, case.parse({"t_final": 1.0}), x0=(1.0, 0.0, 0.0))
