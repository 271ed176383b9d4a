"""The controller (36): the compiled run is the plain-Python run, the MPC inputs computed once."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.loops import simulate
from ccbook.loops._compiled import Horizon, Sizes, closed_loop
from ccbook.sim import _engine as engine


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.fixture(scope="module")
def setup(case):
    params = case.parse({"t_final": 1.5})
    return params, case.sampled(params), case.design(params)


@pytest.mark.parametrize("mode", ["switched", "mpc", "feedback"])
def test_compiled_run_is_the_plain_python_run(case, setup, mode):
    params, _, design = setup
    runs, logs = [], []
    for run in (simulate, engine.simulate):  # the compiled loop (after prepare) and the engine, call by call
        law = case.controller(design, params, mode)
        runs.append(
            run(
                case.plant(params),
                law,
                params["x0"],
                t_final=1.5,
                dt=params["dt"],
                disturbance=case.disturbance(params),
            )
        )
        logs.append(law.log)
    a, b = runs
    for key in ("x", "u", "w", "updates"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
    assert a.signals.keys() == b.signals.keys() == {"x_lo1", "x_lo2", "x_hi1", "x_hi2", "mode", "u_hat1"}
    for key in a.signals:
        np.testing.assert_array_equal(a.signals[key], b.signals[key])
    for key in ("t", "z", "u", "mode", "level", "mpc_status", "mpc_state_slack", "sample_gap"):
        assert len(logs[0][key]) == len(logs[1][key]) == 8
        assert all(np.array_equal(x, y) for x, y in zip(logs[0][key], logs[1][key])), key
    mode_signal = a.signals["mode"][np.searchsorted(a.t, logs[0]["t"])]
    np.testing.assert_array_equal(mode_signal, logs[0]["mode"])
    assert (np.array(logs[0]["mode"]) == 0).sum() == {"switched": 4, "mpc": 8, "feedback": 0}[mode]


def test_the_mpc_inputs_are_kept_across_runs(case, setup, monkeypatch):
    params, _, design = setup
    law = case.controller(design, params, "switched")
    first = case.run(design, params, controller=law)
    calls = []
    monkeypatch.setattr(law.mpc, "solve", lambda *a, **k: calls.append(a))  # a second run solves nothing
    again = case.run(design, params, controller=law)
    np.testing.assert_array_equal(first.x, again.x)
    assert calls == [] and law.log["mode"][:5] == [0.0, 0.0, 0.0, 0.0, 1.0]
    longer = dict(params, t_final=2.0)  # beyond the inputs computed: the new samples are inside ℛ
    assert len(case.run(design, longer, controller=law).t) == 2001 and calls == []


def test_an_mpc_sample_without_its_input_sends_nothing(case, setup):
    params, _, design = setup
    law = case.controller(design, params, "switched")  # not prepared: no MPC input computed
    plant, w = case.plant(params).kernel, case.disturbance(params).kernel
    x0, sizes = np.array(params["x0"], float), Sizes(1, 1, len(law.signal_names), law.state_size)
    count, diverged, trace = closed_loop(plant, law.kernel, w, x0, Horizon(300, params["dt"]), sizes)
    U = trace.U
    assert diverged and count < 300 and np.isnan(U[0, 0])
