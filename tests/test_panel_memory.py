"""The Explore panels do not grow: every store of compiled problems a case keeps is bounded.

A panel's slider move calls ``case.explore_compute`` (the panel's compute step; its hints call
``case.design`` on the same instance, so through the same stores). The suite drives each panel through a
few moves that change the compiled problem's structure and checks that the stores stay at their bound;
``pytest -m memory`` drives 300 distinct moves per panel and checks the process's memory (README).
"""

import gc
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from ccbook.cases import CASES, get_case
from ccbook.cases._base import KEPT
from ccbook.errors import CcbookError
from ccbook.methods.ism import _theorem4 as theorem4

#: a slider of each panel that changes its compiled problem's structure, the store that fills up and the
#: direction of the moves (where designs exist; smaller MPC horizons solve faster)
STRUCTURAL = {
    "saturation-demo": None,  # no slider does
    "pendulum": None,
    "ip-example": ("N", "compiled", -1),  # the MPC's horizon
    "et-example": None,
    "omr": ("x_max", "compiled", 1),  # a face of the polytope (95)
    "umr-lemniscate": None,  # the vertices and faces of Lemma 11 are Parameters (tests/methods/ism)
    "umr-sine": None,
    "umr-et": ("omega_max", "compiled", 1),  # D = B diag(ω_max, v_max)
}


def _grid(param, fine: int = 1) -> np.ndarray:
    low, high, step = param.slider
    return np.round(np.arange(low, high + step / (2 * fine), step / fine), 10)


def _value(param, v):
    return int(v) if isinstance(param.default, int) and not isinstance(param.default, bool) else float(v)


def _stores(case) -> dict:
    """The size of every bounded store of ``case`` (name → (entries, bound))."""
    out = {"compiled": (len(case._compiled), KEPT)}
    for key in case._compiled:
        problem = case._compiled.peek(key)
        if isinstance(problem, theorem4.Theorem4Problem):
            out[f"lemma11 {key[1]}"] = (len(problem._cache), theorem4.KEPT)
    if "_explore_h_bar" in case.__dict__:
        out["h_bar"] = (len(case._explore_h_bar), KEPT)
    return out


def _compute(case, values) -> bool:
    try:
        case.explore_compute(values)
    except CcbookError:  # the panel shows the error and keeps its last good design
        return False
    return True


@pytest.mark.parametrize("name", sorted(CASES))
def test_moving_a_structural_slider_keeps_the_stores_at_their_bound(name):
    case = get_case(name)
    assert _compute(case, {})
    if STRUCTURAL[name] is not None:
        slider, store, way = STRUCTURAL[name]
        param = case.param(slider)
        grid = _grid(param)
        start = int(np.argmin(np.abs(grid - param.default)))
        bound = _stores(case)[store][1]
        steps = [grid[(start + way * k) % len(grid)] for k in range(1, bound + 2)]
        solved = [_compute(case, {slider: _value(param, v)}) for v in steps]
        assert sum(solved) >= bound  # the moves compiled new problems (evicting the oldest)
        assert _stores(case)[store] == (bound, bound)
    for store, (size, bound) in _stores(case).items():
        assert size <= bound, f"{name}: {store} holds {size} > {bound}"


def test_a_problem_evicted_and_built_again_gives_the_same_design():
    case = get_case("omr")
    first = case.design({"x_max": 1.6})
    for x in (1.65, 1.7, 1.75, 1.8, 1.85):  # KEPT + 1 other boxes push it out
        case.design({"x_max": x})
    assert ("problem", "valid", *case.problem_key(case.parse({"x_max": 1.6}))) not in case._compiled
    again = case.design({"x_max": 1.6})
    for key, m in first.matrices.items():
        np.testing.assert_array_equal(again.matrices[key], m, err_msg=key)


@pytest.mark.parametrize("name", ["umr-lemniscate", "umr-sine"])
def test_the_reference_speed_is_re_solved_in_one_design_object(name):
    """ω0 is in no key: one Theorem 4 object per form, each solve with its own reference."""
    case = get_case(name)
    for omega0 in (0.1, 0.12, 0.14):
        kept = case.design({"omega0": omega0})
        fresh = case.rebuild({"omega0": omega0})  # a new object built for this reference
        assert kept.scalars["v_d_max"] == fresh.scalars["v_d_max"] and kept.certified == fresh.certified
        for key, m in fresh.matrices.items():
            np.testing.assert_array_equal(kept.matrices[key], m, err_msg=key)
    problems = [key for key in case._compiled if key[0] == "problem"]
    assert problems == [("problem", "valid")]


def _moves(case, count: int, seed: int = 0):
    """``count`` distinct settings, each one slider moved from the last good setting (sent back).

    Values on the slider's grid refined tenfold (the readout takes typed values), so that a panel with
    one slider has ``count`` distinct settings too.
    """
    rng = np.random.default_rng(seed)
    sliders = [p for p in case.params if p.slider is not None]
    grids = {p.name: _grid(p, 1 if isinstance(_value(p, 0), int) else 10) for p in sliders}
    values, seen = case.defaults(), set()
    for i in range(100 * count):  # bounded: a panel without ``count`` distinct settings fails, not hangs
        if len(seen) == count:
            return
        param = sliders[i % len(sliders)]
        new = dict(values, **{param.name: _value(param, rng.choice(grids[param.name]))})
        key = tuple(sorted((k, repr(v)) for k, v in new.items()))
        if key in seen:
            continue
        seen.add(key)
        if (yield new):  # a good setting is the next one's start (after an error the panel moves back)
            values = new
    raise AssertionError(f"{case.name}: fewer than {count} distinct settings")


def _rss_mib() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def _drive(name: str, count: int) -> tuple[float, int, dict]:
    """The growth of the resident set [MiB] over ``count`` moves, the moves solved and the stores."""
    case = get_case(name)
    assert _compute(case, {})
    gc.collect()
    before = _rss_mib()
    moves, solved = _moves(case, count), 0
    values = next(moves)
    while True:
        good = _compute(case, values)
        solved += good
        try:
            values = moves.send(good)
        except StopIteration:
            break
    gc.collect()
    return _rss_mib() - before, solved, _stores(case)


@pytest.mark.memory
@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="reads the resident set from /proc")
@pytest.mark.parametrize("name", sorted(CASES))
def test_300_distinct_moves_grow_the_process_by_less_than_50_mib(name):
    """The resident set size after 300 moves exceeds the one after the panel's first drawing by < 50 MiB.

    The resident set, not tracemalloc: it is what runs a shared server out of memory, and it counts what
    the solvers (Rust) and numba allocate, which tracemalloc does not see. It is read after the first
    computation (imports, numba's loading of its compiled loops and the first problem are behind it), so
    the bounded stores filling up are part of the growth measured. Each panel runs in a new process: memory
    another panel freed cannot hide a growth.
    """
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        grown, solved, stores = pool.submit(_drive, name, 300).result()
    print(f"{name}: +{grown:.1f} MiB over 300 moves, {solved} solved, stores {stores}")  # shown by -rA
    assert solved >= 30, f"{name}: only {solved} of 300 moves solved"
    for store, (size, bound) in stores.items():
        assert size <= bound, f"{name}: {store} holds {size} > {bound}"
    assert grown < 50, f"{name}: +{grown:.0f} MiB over 300 moves ({solved} solved)"
