"""The unit-vector tracking law (106)-(116) as a kernel: compiled and plain-Python runs, divergence."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.errors import InvalidInput
from ccbook.limits import MAX_STEPS
from ccbook.loops import compiled_path, simulate
from ccbook.methods.ism._unit_vector import SIGNALS, TrackingIsm, UnitVectorGain
from ccbook.sim import _engine as engine
from ccbook.sim.plants._unicycle import Unicycle


def _same(fast, ref, atol=1e-12):
    assert fast.x.shape == ref.x.shape and fast.diverged == ref.diverged
    np.testing.assert_array_equal(fast.t, ref.t)
    np.testing.assert_array_equal(fast.updates, ref.updates)
    for a, b in ((fast.x, ref.x), (fast.u, ref.u), (fast.w, ref.w)):
        np.testing.assert_allclose(a, b, rtol=0, atol=atol)
    assert set(fast.signals) == set(ref.signals) == set(SIGNALS)
    for key, value in ref.signals.items():
        np.testing.assert_allclose(fast.signals[key], value, rtol=0, atol=atol, err_msg=key)


@pytest.mark.parametrize("form", ["valid", "thesis"])
@pytest.mark.parametrize("name", ["umr-lemniscate", "umr-sine"])
def test_the_compiled_run_is_the_plain_python_run_for_every_mode(name, form):
    case = get_case(name)
    base = case.thesis_setting() if form == "thesis" else {}
    design = case.design(case.parse(dict(base, t_final=1.0)))
    for mode in case.controllers:
        for slip in ("thesis", "extreme"):
            p = case.parse(dict(base, t_final=1.0, controller=mode, slip=slip))
            law, plant, w = case.controller(design, p), case.plant(p), case.disturbance(p)
            assert compiled_path(plant, law, w)
            fast = case.run(design, p)
            ref = engine.simulate(plant, law, p["pose0"], t_final=1.0, dt=p["dt"], disturbance=w)
            _same(fast, ref)
            assert np.ptp(fast.w[:, 0]) > 0 and np.ptp(fast.signals["e1"]) > 0  # not a constant run


def test_divergence_stops_both_paths_at_the_same_step():
    case = get_case("umr-lemniscate")
    p = case.parse({"t_final": 20.0, "controller": "linear"})
    m = case.design(p).matrices
    unstable = [[0.0, 0.0, 0.0], [0.0, 30.0, 0.0]]  # τ2 = 30 e2: ė2 ≈ 30 e2 without wheel limits
    gain = UnitVectorGain(0.05, 0.1, 1.0)
    law = TrackingIsm(
        case.reference(p), unstable, m["A0"], u0max=m["u0max"], gain=gain, dt=p["dt"], mode="linear"
    )
    plant, w = Unicycle(), case.disturbance(p)
    ref = engine.simulate(plant, law, p["pose0"], t_final=20.0, dt=p["dt"], disturbance=w)
    fast = simulate(plant, law, p["pose0"], t_final=20.0, dt=p["dt"], disturbance=w)
    assert ref.diverged and fast.diverged and ref.t.size < 10_001
    np.testing.assert_array_equal(fast.t, ref.t)
    np.testing.assert_allclose(fast.x[:-1], ref.x[:-1], rtol=1e-12)


def test_bad_law_input_and_the_step_limit():
    case = get_case("umr-sine")
    p = case.parse({})
    d = case.design(p)
    with pytest.raises(InvalidInput, match="steps"):
        case.run(d, dict(p, dt=10.0 / (MAX_STEPS + 10), t_final=10.0))
    m = d.matrices
    gain = UnitVectorGain(0.1, 0.0, 0.0)
    with pytest.raises(InvalidInput, match="mode"):
        TrackingIsm(
            case.reference(p), m["K"], m["A0"], u0max=m["u0max"], gain=gain, dt=1e-3, mode="sometimes"
        )
    with pytest.raises(InvalidInput, match="u0max"):
        TrackingIsm(case.reference(p), m["K"], m["A0"], u0max=(0.1, 0.0), gain=gain, dt=1e-3)
