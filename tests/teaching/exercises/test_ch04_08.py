"""Exercise checkers of notebooks 04–08: right answers pass, typical mistakes get their specific message."""

import math

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.sim._unicycle import Lemniscate
from ccbook.studies._feasibility import certified_at, largest, smallest
from ccbook.teaching.exercises import NOT_ATTEMPTED, ch04, ch05, ch06, ch07, ch08

OUT_OF_RANGE = [
    (ch04.smallest_h, 0.7),
    (ch04.tuning, (0.6, 40.0)),
    (ch04.smallest_bias, 6.0),
    (ch04.steady_width, -1.0),
    (ch05.largest_w_max, 2.0),
    (ch05.largest_rho, 0.1),
    (ch05.faster_decay, (0.3, 3.0)),
    (ch05.disturbance_reach, -1.0),
    (ch06.largest_delta, 2.0),
    (ch06.largest_amplitude, 0.7),
    (ch06.fast_robot, (4.0, 500.0)),
    (ch06.rise_time, 1e3),
    (ch07.largest_share, 1.5),
    (ch07.certified_start, (5.0, 0.0, 0.0)),
    (ch07.largest_dmax, 0.8),
    (ch08.largest_h_min, 0.1),
    (ch08.wheel_safe, (-1.0, 0.3)),
    (ch08.speed_budget, 20.0),
]


@pytest.mark.parametrize("check, bad", OUT_OF_RANGE)
def test_unanswered_and_out_of_range(check, bad):
    assert not check(None) and check(None).message == NOT_ATTEMPTED
    verdict = check(bad)
    assert not verdict and ("must" in verdict.message or "need" in verdict.message)


def test_chapter4_smallest_h_is_a_threshold_on_the_grid():
    case = get_case("ip-example")
    base = case.parse({"form": "dissipation"})

    def exists(h):
        return certified_at(case, {**base, "h": h}, need="feasible", retries=2)

    h = smallest(case, base, "h", 0.150, 0.200, step=1e-3, need="feasible", retries=2)
    hi = round(h * 1e3)
    assert h == hi * 1e-3 and exists(h) and not exists((hi - 1) * 1e-3)
    assert ch04.smallest_h(h)
    # Lemma 6's feasibility is not monotone in h: take a larger h whose lower neighbour also has a design
    above = next(k for k in range(hi + 2, hi + 60) if exists(k * 1e-3) and exists((k - 1) * 1e-3))
    assert "smaller" in ch04.smallest_h(above * 1e-3).message
    gap = next((k for k in range(hi + 1, hi + 60) if not exists(k * 1e-3)), None)
    if gap is not None:
        assert "no design" in ch04.smallest_h(gap * 1e-3).message
    assert "multiple" in ch04.smallest_h(hi * 1e-3 + 5e-4).message


def test_chapter4_tuning_accepts_the_grid_point_with_an_inaccurate_status():
    assert ch04.tuning((0.01, 80.00000000000003))  # the grid's own answer at h = 0.15
    assert "no design" in ch04.tuning((0.03, 40.0)).message


def test_chapter4_bias_and_width():
    assert "smaller" in ch04.smallest_bias(2.0).message  # the value shown in the notebook is not the answer
    ip = get_case("ip-example").predictor(get_case("ip-example").parse({}))
    spread = np.abs(ip.D) @ (ip.w_hi - ip.w_lo)
    assert ch04.steady_width(float(-np.linalg.solve(ip.width_matrix(), spread)[0]))
    only_a0 = float(-np.linalg.solve(ip.A0, spread)[0])
    assert "A₀ alone" in ch04.steady_width(only_a0).message


@pytest.fixture(scope="module")
def et_design():
    case = get_case("et-example")
    return case.design(case.parse({}))


def test_chapter5_rho_and_the_reach(et_design):
    case = get_case("et-example")
    base = case.parse({})

    def updates(rho):
        return case.simulate(case.parse({**base, "rho": rho}), "event", et_design)[1]["updates"]

    lo, hi = 0.5, 1.0
    for _ in range(6):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if updates(mid) <= 100 else (lo, mid)
    assert ch05.largest_rho(lo, design=et_design)
    assert "smaller" in ch05.largest_rho(1.0, design=et_design).message  # the default sends more than 100
    assert "larger" in ch05.largest_rho(0.5, design=et_design).message
    R, ones = et_design.matrices["R"], np.ones(2)
    assert ch05.disturbance_reach(float(np.sqrt(ones @ np.linalg.inv(R) @ ones)), design=et_design)
    assert "R⁻¹" in ch05.disturbance_reach(float(np.sqrt(ones @ R @ ones)), design=et_design).message


def test_chapter5_boundary_and_decay():
    assert "smaller" in ch05.largest_w_max(0.4).message
    assert ch05.faster_decay((0.4, 2.0))
    assert "0.16" in ch05.faster_decay((0.5, 3.0)).message


def test_chapter6_thresholds_and_the_fast_robot():
    case = get_case("omr")
    base = case.parse({})
    delta = largest(case, base, "delta_I", 0.04, 0.07, tol=0.03 / 2**7)
    assert 0.04 < delta < 0.07
    assert ch06.largest_delta(delta)
    assert "larger" in ch06.largest_delta(0.03).message
    assert ch06.fast_robot((4.0, 30.0))
    assert "coriolis_bound" in ch06.fast_robot((3.0, 60.0)).message


def test_chapter6_rise_time_and_its_typical_mistakes():
    assert ch06.rise_time(math.log(9) / 5)
    assert "half" in ch06.rise_time(math.log(3) / 5).message
    assert "rough duration" in ch06.rise_time(2 / 5).message


def test_chapter7_checkers():
    case = get_case("umr-lemniscate")
    share = largest(case, {}, "u0_share", 0.3, 0.4, tol=0.1 / 2**4, as_value=lambda s: (s, s))
    assert ch07.largest_share(share) and "smaller" in ch07.largest_share(0.5).message
    ref = np.array([1.0, 0.0, math.pi / 2])
    assert "reference" in ch07.certified_start(ref).message
    assert ch07.certified_start((1.0, -0.001, math.pi / 2 - 0.005))
    assert "outside" in ch07.certified_start((1.0, 0.01, math.pi / 2)).message
    tau2 = 0.7 - Lemniscate(0.15).bounds()["v_max"]
    assert ch07.largest_dmax(((1 - 0.3) * tau2 - 0.05) / math.hypot(0.7, 3.0))
    assert "(1 − s)" in ch07.largest_dmax((tau2 - 0.05) / math.hypot(0.7, 3.0)).message


def test_chapter8_checkers():
    lap = Lemniscate(0.15).bounds()
    assert ch08.wheel_safe((3.0 - lap["omega_max"], 0.7 - lap["v_max"]))
    assert "exceed" in ch08.wheel_safe((4.1663, 1.1472)).message  # the printed τ̄
    assert "larger" in ch08.wheel_safe((1.0, 0.2)).message
    assert ch08.speed_budget(0.7 - math.sqrt(5) * 0.25)
    assert "t = 0" in ch08.speed_budget(0.7 - 2 * 0.25).message
    assert "printed budget" in ch08.speed_budget(0.7 + math.sqrt(5) * 0.25).message
    assert "larger" in ch08.largest_h_min(0.001).message  # the default, shown in the notebook, is not it
