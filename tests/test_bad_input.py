"""Every public constructor refuses NaN and wrong shapes with an InvalidInput naming the argument."""

import numpy as np
import pytest

from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput
from ccbook.methods._saturation import SaturationProblem
from ccbook.sim._controllers import EventTriggered, Linear, SampleAndHold, SaturatedLinear
from ccbook.sim._disturbances import Constant, RandomPiecewise, Sinusoid, WorstCase
from ccbook.sim.plants import LinearPlant

NAN2 = np.array([[1.0, np.nan], [0.0, 1.0]])
A = np.array([[0.0, 1.0], [1.0, 0.0]])
B = np.array([[0.0], [1.0]])

CASES = [
    (lambda: Ellipsoid(NAN2), "P"),
    (lambda: Ellipsoid(-np.eye(2)), "P"),
    (lambda: Ellipsoid(np.eye(2), [0.0]), "center"),
    (lambda: Polytope(np.zeros((0, 3))), "b"),
    (lambda: Polytope([[np.nan, 0.0]]), "b"),
    (lambda: Polytope.box([1.0, np.nan]), "upper"),
    (lambda: LinearPlant(NAN2, B), "A"),
    (lambda: LinearPlant(A, [[1.0, 2.0, 3.0]]), "B"),
    (lambda: LinearPlant(A, B, D=np.ones((3, 1))), "D"),
    (lambda: LinearPlant(A, B, u_max=-1.0), "u_max"),
    (lambda: Linear([[np.nan, 0.0]]), "K"),
    (lambda: SaturatedLinear([[1.0, 0.0]], np.nan), "u_max"),
    (lambda: SampleAndHold(Linear([[1.0]]), np.nan), "h"),
    (lambda: EventTriggered(Linear([[1.0]]), lambda t, x, u: True, -0.1), "h_min"),
    (lambda: Constant([np.nan]), "value"),
    (lambda: Sinusoid(np.nan, 1.0), "amplitude"),
    (lambda: WorstCase([[1.0, 0.0]], -1.0), "bound"),
    (lambda: RandomPiecewise([1.0], -1.0, np.random.default_rng(0), t_final=1.0), "hold"),
    (lambda: SaturationProblem(NAN2, B), "A"),
    (lambda: SaturationProblem(A, np.ones((2, 2, 1))), "B"),
]


@pytest.mark.parametrize("make, argument", CASES)
def test_constructor_names_the_bad_argument(make, argument):
    with pytest.raises(InvalidInput) as info:
        make()
    assert info.value.argument == argument
    assert argument in str(info.value)


# Issue 10: the Python API names the argument, the value and what is allowed.
def _sat_case():
    from ccbook.cases import get_case

    return get_case("saturation-demo")


def _lemma7(vertices):
    from ccbook.methods.sampled._lemma7 import Lemma7Problem
    from ccbook.sim.plants import EtExamplePlant as P

    return Lemma7Problem(P.A0, P.B, P.D, polytope=Polytope.box([2.0, 1.0]), vertices=vertices)


def _interval(n):
    from ccbook.methods.interval._feedback import IntervalFeedbackProblem

    return IntervalFeedbackProblem(n, 1, Polytope.box([7.0, 7.0]))


def _design_saturation(B, u_max=1.0):
    return SaturationProblem(A, B, through_x0=False).solve(u_max)


def _pendulum(**kw):
    from ccbook.sim.plants import Pendulum

    return Pendulum(**kw)


ISSUE_10 = [
    (lambda: Ellipsoid(np.eye(2) * (1 + 1j)), "P", "complex"),
    (lambda: LinearPlant(A.astype(complex) + 1j, B), "A", "complex"),
    (lambda: Ellipsoid(np.array([[np.complex128(1 + 1j), 0], [0, 1]], dtype=object)), "P", "complex"),
    (lambda: Ellipsoid(1e-320 * np.eye(2)), "P", "well conditioned"),
    (lambda: Polytope.box([[1, 2], [3, 4]]), "upper", "vector"),
    (lambda: _pendulum(delta_p=np.nan), "delta_p", "NaN"),
    (lambda: _lemma7(0), "vertices", "integer"),
    (lambda: Ellipsoid(np.zeros((0, 0))), "P", "empty"),
    (lambda: _design_saturation(np.zeros((2, 0))), "B", "column"),
    (lambda: _design_saturation(np.zeros((3, 1))), "B", "shape"),
    (lambda: _design_saturation(B, [1.0, 2.0]), "u_max", "length 1"),
    (lambda: _design_saturation(B, []), "u_max", "length 1"),
    (lambda: _interval(2.0), "n", "integer"),
    (lambda: _sat_case().parse("u_max=1"), "setting", "mapping"),
    (lambda: Polytope([[1e308, 0.0]]), "b", "at most"),
    (lambda: Ellipsoid(np.eye(2)).boundary(-1), "num", "integer"),
]


@pytest.mark.parametrize("make, argument, words", ISSUE_10)
def test_issue10_api_errors_name_argument_value_and_allowed(make, argument, words):
    with pytest.raises(InvalidInput) as info:
        make()
    assert info.value.argument == argument
    assert words in str(info.value) and str(info.value).startswith(f"{argument} = ")


def test_simulate_refuses_a_controller_or_disturbance_of_the_wrong_size():
    from ccbook.sim._engine import simulate

    plant = LinearPlant(A, B, D=B)
    with pytest.raises(InvalidInput, match="controller"):
        simulate(plant, Linear([[1.0, 2.0, 3.0]]), [0.0, 0.0], t_final=1.0)
    with pytest.raises(InvalidInput, match="must return 1 value") as info:
        simulate(plant, Linear([[1.0, 2.0]]), [0.0, 0.0], t_final=1.0, disturbance=Constant([1.0, 2.0]))
    assert info.value.argument == "disturbance"


def test_a_case_refuses_a_design_of_another_case_and_parses_a_raw_mapping():
    from ccbook.cases import get_case

    sat = _sat_case()
    design = sat.design({"u_max": 1})  # a raw, partial mapping is parsed like --set values
    assert design.certified
    with pytest.raises(InvalidInput, match="design of 'saturation-demo'"):
        get_case("pendulum").simulate({}, design=design)
    with pytest.raises(InvalidInput, match="u_max"):
        sat.design({"u_max": "lots"})


def test_messages_show_numbers_as_numbers():
    with pytest.raises(InvalidInput) as info:
        _sat_case().parse({"u_max": np.array([2e4])})
    assert "u_max = [2" not in str(info.value)
    from ccbook.errors import InfeasibleDesign

    text = str(InfeasibleDesign("c", "r", {"u_max": np.array([2.0]), "x0": np.array([0.5, 0.0])}))
    assert "u_max = 2," in text and "x0 = [0.5, 0]" in text


def test_param_reads_text_strictly_and_counts_vector_entries():
    case = _sat_case()
    for text in ("１", "1_0", "nan", "inf", "0x1", " "):
        with pytest.raises(InvalidInput, match="must be a number"):
            case.parse({"u_max": text})
    with pytest.raises(InvalidInput, match="needs 2 comma-separated numbers"):
        case.parse({"x0": "0.1"})
    with pytest.raises(InvalidInput, match="needs 2 comma-separated numbers"):
        case.parse({"x0": [0.1, 0.0, 0.0]})
    assert case.parse({"u_max": " 1.5e0 ", "x0": "0.1, -0.2"})["x0"] == (0.1, -0.2)


def test_bisection_and_steps_are_bounded_before_work_starts():
    from ccbook.methods.sampled._algorithm52 import largest_feasible
    from ccbook.sim._engine import simulate

    calls = []

    def test(h):
        calls.append(h)
        return 1.0, object()

    for tol in (1e-300, 1e-14):
        with pytest.raises(InvalidInput, match="tol") as info:
            largest_feasible(test, 0.05, 0.5, tol=tol)
        assert "limit" in str(info.value) or "spacing" in str(info.value)
    assert calls == []
    with pytest.raises(InvalidInput, match="t_final/dt.*1,000,000"):
        simulate(LinearPlant(A, B), Linear([[-2.0, -2.0]]), [0.1, 0.0], t_final=1e3, dt=1e-6)
    with pytest.raises(InvalidInput, match="t_final/h.*100,000"):
        simulate(LinearPlant(A, B), SampleAndHold(Linear([[-2.0, -2.0]]), 1e-9), [0.1, 0.0], t_final=1.0)


def test_sample_and_hold_faster_than_the_step_samples_every_step():
    from ccbook.sim._engine import simulate

    traj = simulate(
        LinearPlant(A, B), SampleAndHold(Linear([[-2.0, -2.0]]), 1e-5), [0.1, 0.0], t_final=0.01, dt=1e-3
    )
    assert traj.updates.size == 10


def test_panel_says_invalid_input_for_a_value_that_is_not_admissible():
    from ccbook.cases import explore_case

    panel = explore_case("saturation-demo")
    good = panel.result
    panel.fixed["x0"] = (5.0, 0.0)  # outside the state box: not admissible, not "infeasible"
    assert panel.update() is False
    assert "Invalid input" in panel.status.value and "Infeasible" not in panel.status.value
    assert "x0 = [5, 0]" in panel.status.value and panel.result is good
    panel.fixed["x0"] = (0.5, 0.0)
    panel.controls["u_max"].value = 0.3
    assert "Infeasible" in panel.status.value


def test_the_printed_algorithm_5_2_is_bounded_too():
    from ccbook.thesis.ch5 import algorithm_5_2_as_printed

    calls = []

    def test(h):
        calls.append(h)
        return 1.0, None

    with pytest.raises(InvalidInput, match="tol"):
        algorithm_5_2_as_printed(test, 0.05, 0.5, tol=1e-300)
    assert calls == []
    assert algorithm_5_2_as_printed(test, 0.05, 0.5, tol=0.01) > 0.05 and len(calls) == 6
