"""ErrorFeedback (pose → e → τ → wheels) around chapter 5's sampled laws: compiled and plain-Python runs."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.loops import compiled_path, simulate
from ccbook.sim import _engine as engine
from ccbook.sim._controllers import SampleAndHold, SaturatedLinear
from ccbook.sim._error_feedback import FEEDBACK_SIGNALS, ErrorFeedback
from ccbook.sim._unicycle import Lemniscate, tracking_errors
from ccbook.sim.plants._unicycle import Unicycle

#: a setting where the printed (thesis) forms of Lemmas 7-9 have a solution (not certified)
ET_THESIS = {"form": "thesis", "kappa2": 0.001, "gamma3": 200.0, "p_ratio": 1.2}


def _same(fast, ref):
    assert fast.x.shape == ref.x.shape and fast.diverged == ref.diverged
    np.testing.assert_array_equal(fast.updates, ref.updates)
    for a, b in ((fast.x, ref.x), (fast.u, ref.u), (fast.w, ref.w)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    assert set(fast.signals) == set(ref.signals)
    for key, value in ref.signals.items():
        np.testing.assert_allclose(fast.signals[key], value, rtol=0, atol=1e-12, err_msg=key)


@pytest.fixture(scope="module")
def designs():
    case = get_case("umr-et")
    return {
        form: case.design(case.parse(dict(over, t_final=2.0)))
        for form, over in (("valid", {}), ("thesis", ET_THESIS))
    }


@pytest.mark.parametrize("slips", ["thesis", "random"])
@pytest.mark.parametrize("form", ["valid", "thesis"])
def test_every_law_compiled_is_the_plain_python_run(designs, form, slips):
    case = get_case("umr-et")
    over = ET_THESIS if form == "thesis" else {}
    p = case.parse(dict(over, t_final=2.0, slips=slips))
    for name in case.controllers:
        law, plant, w = case.controller(designs[form], p, name), case.plant(p), case.disturbance(p)
        assert compiled_path(plant, law, w)
        fast = case.run(designs[form], p, controller=name)
        ref = engine.simulate(plant, law, p["pose0"], t_final=2.0, dt=p["dt"], disturbance=w)
        _same(fast, ref)
        assert ref.updates.size > 10 and set(FEEDBACK_SIGNALS) <= set(ref.signals)
        ref_pose = Lemniscate(p["omega0"]).pose(ref.t[:-1])  # the signals are the errors (97) of the run
        e = np.column_stack([ref.signals[k][:-1] for k in ("e1", "e2", "e3")])
        np.testing.assert_allclose(e, tracking_errors(ref.x[:-1], ref_pose), rtol=0, atol=1e-12)


def test_the_wheel_command_or_tau_is_held_between_updates(designs):
    case = get_case("umr-et")
    p = case.parse({"t_final": 2.0})
    held, tau = (case.run(designs["valid"], p, controller=n) for n in ("switched-wheels", "switched"))

    def quiet(traj):  # steps without an update
        return np.flatnonzero(np.isin(traj.t[:-1], traj.updates, invert=True))

    k = quiet(held)
    assert k.size > 1000
    np.testing.assert_array_equal(held.u[k], held.u[k - 1])  # the same (v, ω)
    k = quiet(tau)
    np.testing.assert_array_equal(tau.signals["tau1"][k], tau.signals["tau1"][k - 1])
    assert np.all(tau.u[k, 1] != tau.u[k - 1, 1])  # τ held: ω = ω_d(t) − τ1 moves


def test_a_plain_inner_controller_runs_in_python_with_its_updates(designs):
    case = get_case("umr-et")
    p = case.parse({"t_final": 1.0})
    kernel_law = case.controller(designs["valid"], p, "event")

    class Mine:  # a controller of one's own on e: the event law itself, called through its __call__
        p = 2

        def reset(self):
            kernel_law.inner.reset()

        def __call__(self, t, e):
            out = kernel_law.inner(t, e)
            self.updated = kernel_law.inner.updated
            return out

    own = ErrorFeedback(Mine(), Lemniscate(p["omega0"]))
    assert not compiled_path(case.plant(p), own)
    mine, ref = (
        case.run(designs["valid"], p, controller=own),
        case.run(designs["valid"], p, controller="event"),
    )
    np.testing.assert_array_equal(mine.updates, ref.updates)
    np.testing.assert_allclose(mine.x, ref.x, rtol=0, atol=1e-12)


def test_divergence_stops_both_paths_at_the_same_step(designs):
    case = get_case("umr-et")
    p = case.parse({"t_final": 10.0})
    unstable = np.array([[0.0, 0.0, 0.0], [0.0, 30.0, 0.0]])  # τ2 = 30 e2: ė2 ≈ 30 e2 without wheel limits
    law = ErrorFeedback(SampleAndHold(SaturatedLinear(unstable, (1e12, 1e12)), p["h_min"]), Lemniscate())
    plant, w = Unicycle(), case.disturbance(p)
    slow = engine.simulate(plant, law, p["pose0"], t_final=10.0, dt=p["dt"], disturbance=w)
    fast = simulate(plant, law, p["pose0"], t_final=10.0, dt=p["dt"], disturbance=w)
    assert slow.diverged and fast.diverged and slow.t.size < 10_001
    np.testing.assert_array_equal(fast.t, slow.t)
    np.testing.assert_array_equal(fast.updates, slow.updates)
    np.testing.assert_allclose(fast.x[:-1], slow.x[:-1], rtol=1e-12)
