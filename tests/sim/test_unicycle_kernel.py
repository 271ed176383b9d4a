"""The compiled loop of umr-et (sim.unicycle_kernel, methods.sampled.tracking_loop) against the engine.

For every controller each robot case offers, both forms and both slip choices, the compiled run and
``engine.simulate`` on the case's own plant, law and slips agree to round-off, with the same update
instants; objects given by the user go through the engine; divergence and the step limit behave as in
the engine.
"""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InvalidInput
from ccbook.limits import MAX_STEPS
from ccbook.sim.engine import simulate
from ccbook.sim.unicycle import Lemniscate, Unicycle

#: a setting where the printed (thesis) forms of Lemmas 7-9 have a solution (not certified)
ET_THESIS = {"form": "thesis", "kappa2": 0.001, "gamma3": 200.0, "p_ratio": 1.2}


def _reference(case, design, params, name):
    law = case.controller(design, params, name)
    w = case.disturbance(params, design)
    return simulate(case.plant(params), law, params["pose0"], t_final=params["t_final"], dt=params["dt"],
                    disturbance=w)  # fmt: skip


def _same(fast, ref):
    assert fast.x.shape == ref.x.shape and fast.diverged == ref.diverged
    np.testing.assert_array_equal(fast.t, ref.t)
    np.testing.assert_array_equal(fast.updates, ref.updates)
    for a, b in ((fast.x, ref.x), (fast.u, ref.u), (fast.w, ref.w)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    assert set(fast.signals) == set(ref.signals)
    for key, value in ref.signals.items():
        np.testing.assert_allclose(fast.signals[key], value, rtol=0, atol=1e-12, err_msg=key)


@pytest.fixture(scope="module")
def et_designs():
    case = get_case("umr-et")
    return {form: case.design(case.parse(dict(over, t_final=4.0)))
            for form, over in (("valid", {}), ("thesis", ET_THESIS))}  # fmt: skip


@pytest.mark.parametrize("slips", ["thesis", "random"])
@pytest.mark.parametrize("form", ["valid", "thesis"])
@pytest.mark.parametrize("name", get_case("umr-et").controllers)
def test_umr_et_compiled_loop_is_the_engine_run(et_designs, form, name, slips):
    case = get_case("umr-et")
    over = ET_THESIS if form == "thesis" else {}
    params = case.parse(dict(over, t_final=4.0, slips=slips))
    design = et_designs[form]
    fast, ref = case.run(design, params, controller=name), _reference(case, design, params, name)
    _same(fast, ref)
    assert ref.updates.size > 10


def test_user_objects_go_through_the_engine(et_designs):
    case = get_case("umr-et")
    params = case.parse({"t_final": 2.0})
    design = et_designs["valid"]
    law = case.controller(design, params, "event")
    traj = case.run(design, params, controller=law)
    assert law.signals and traj.updates.size == _reference(case, design, params, "event").updates.size
    slips = case.disturbance(params)
    _same(case.run(design, params, disturbance=slips), _reference(case, design, params, "switched"))


def test_divergence_of_the_sampled_loop_matches_the_engine(et_designs):
    from ccbook.methods.sampled.tracking_loop import simulate_tracking
    from ccbook.sim.controllers import SampleAndHold, SaturatedLinear
    from ccbook.sim.error_feedback import ErrorFeedback

    case = get_case("umr-et")
    params = case.parse({"t_final": 10.0})
    law = case.law_data(et_designs["valid"], params)
    unstable = np.array([[0.0, 0.0, 0.0], [0.0, 30.0, 0.0]])
    law["gains"] = dict(law["gains"], K=unstable)
    law["tau_max"] = (1e12, 1e12)
    ref_law = ErrorFeedback(SampleAndHold(SaturatedLinear(unstable, law["tau_max"]), params["h_min"]),
                            Lemniscate(params["omega0"]))  # fmt: skip
    plant, w = Unicycle(), case.disturbance(params)
    ref = simulate(plant, ref_law, params["pose0"], t_final=10.0, dt=params["dt"], disturbance=w)
    fast = simulate_tracking("every-h_min", **law, reference=Lemniscate(params["omega0"]), plant=plant,
                             x0=params["pose0"], t_final=10.0, dt=params["dt"], disturbance=w)  # fmt: skip
    assert ref.diverged and fast.diverged and ref.t.size < 10_001
    np.testing.assert_array_equal(fast.t, ref.t)
    np.testing.assert_array_equal(fast.updates, ref.updates)
    np.testing.assert_allclose(fast.x[:-1], ref.x[:-1], rtol=1e-12)


def test_step_limit_is_checked_before_any_work(et_designs):
    from ccbook.methods.sampled.tracking_loop import simulate_tracking

    case = get_case("umr-et")
    params = case.parse({})
    law = case.law_data(et_designs["valid"], params)
    kw = dict(law, reference=None, plant=case.plant(params), x0=params["pose0"], disturbance=None)
    with pytest.raises(InvalidInput, match="steps"):
        simulate_tracking("switched", **kw, t_final=10.0, dt=10.0 / (MAX_STEPS + 10))
    with pytest.raises(InvalidInput, match="kind"):
        simulate_tracking("sometimes", **kw, t_final=1.0, dt=1e-3)
