"""Theorem 3's chain (ccbook.methods.sampled._theorem3), one for both plants: the designs of before, exactly.

``theorem3_reference.json`` was captured from the two chains that lived in ``cases/et_chain.py`` and
``cases/umr_et_chain.py`` before they became this one (issue 17): for each setting, a SHA-256 digest of
every piece of the chain (the design as the command line prints it, without its solve time, and its
params; Lemmas 7, 8 and 9 likewise; the exact check with its radii; ε's radius; the level of x(0);
et-example's threshold-set boundary), beside readable figures (h̄, certified, the failed hypotheses), the
Explore panel's warm-started Lemma 9 searches over a sequence of moves, and the errors of bad settings.
A digest compares every number to the last bit: floats are written with ``repr``.
"""

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from ccbook import from_matrices, get_case
from ccbook.errors import CcbookError, InvalidInput
from ccbook.methods.sampled import _tracking_data as td
from ccbook.methods.sampled._box_data import SECTION54, box_data, box_problem
from ccbook.methods.sampled._theorem3 import Theorem3Problem
from ccbook.methods.sampled._theorem3_data import ChainOptions

REFERENCE = json.loads((Path(__file__).with_name("theorem3_reference.json")).read_text())


def _plain(v):
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, float | np.floating):
        return float(v)
    return v


def _digest(part) -> str:
    return hashlib.sha256(json.dumps(part, allow_nan=True).encode()).hexdigest()[:20]


def _design(d) -> dict:
    out = d.to_dict()
    out.pop("solve_ms")
    out["params"] = dict(d.params)
    return _plain(out)


def _pieces(result) -> dict:
    out = {k: _design(result[k]) for k in ("design", "lemma7", "lemma8", "lemma9")}
    out["check"] = _plain(dict(result["check"]))
    out.update(radius=float(result["radius"]), x0_threshold_level=float(result["x0_threshold_level"]))
    if "edge" in result:
        out["edge"] = _plain(result["edge"])
    return out


def _case(name):
    if name == "custom-sampled":
        A, B = np.array([[0.0, 1.0], [0.0, -2.0]]), np.array([[0.0], [1.0]])
        return from_matrices("sampled", A=A, B=B, box=(1.5, 1.5), u_max=6.0, t_final=2.0, w_bar=0.2)
    return get_case(name)


@pytest.mark.parametrize(
    "entry", REFERENCE["chains"], ids=lambda e: f"{e['case']}-{e['form']}-{'-'.join(map(str, e['over']))}"
)
def test_the_chain_gives_the_captured_design_and_pieces(entry):
    case = _case(entry["case"])
    result = case.chain(case.parse(entry["over"]), entry["form"])
    d = result["design"]
    assert (d.scalars["h_bar"], d.certified, d.failures()) == (
        entry["h_bar"],
        entry["certified"],
        entry["failures"],
    )
    got = {k: _digest(v) for k, v in _pieces(result).items()}
    assert got == entry["digests"]


def test_the_panel_warm_started_searches_give_the_captured_designs():
    """The Explore panel's chain: Lemma 9's grid search from the h̄ of the move before, over six moves."""
    case = get_case("umr-et")
    for entry in REFERENCE["panel"]:
        result = case.explore_compute(case.parse(entry["over"]))
        d = result["design"]
        row = (d.scalars["h_bar"], d.scalars["lemma9_tests"], d.certified, int(result["traj"].updates.size))
        assert row == (entry["h_bar"], entry["lemma9_tests"], entry["certified"], entry["updates"])
        assert _digest(_design(d)) == entry["digest"]


@pytest.mark.parametrize("entry", REFERENCE["errors"], ids=lambda e: f"{e['case']}-{e['form']}-{e['over']}")
def test_bad_settings_give_the_captured_errors(entry):
    case = get_case(entry["case"])
    with pytest.raises(CcbookError) as info:
        case.chain(case.parse(entry["over"]), entry["form"])
    exc = info.value
    assert (type(exc).__name__, str(exc)) == (entry["type"], entry["text"])
    assert _plain(exc.to_dict()) == entry["dict"]


def test_a_slider_move_computes_the_derived_setting_once(monkeypatch):
    """Two parses (the panel, then explore_compute), problem key, compiled problem, chain: one setting."""
    calls = []
    real = td.tracking_setting

    def counted(p):
        calls.append(p["d_max"])
        return real(p)

    monkeypatch.setattr(td, "tracking_setting", counted)
    case = get_case("umr-et")
    case.explore_compute(case.parse({}))
    assert calls == [0.005]  # the first move also compiles the problems: still one setting
    for d_max in (0.004, 0.006):
        calls.clear()
        case.explore_compute(case.parse({"d_max": d_max}))
        assert calls == [d_max]
    calls.clear()
    case.explore_compute(case.parse({"d_max": 0.006, "rho": 2.0}))  # ρ does not enter the setting
    assert calls == []


def test_the_cache_follows_every_key_it_depends_on():
    case = get_case("umr-et")
    base = case.parse({})
    cache = td.SettingCache()
    first = cache(base)
    assert cache(dict(base, rho=2.0)) is first
    for key, value in (("omega0", 0.12), ("t_final", 30.0), ("x_max", 1.6), ("pose0", (0.9, 0.0, 1.1))):
        p = case.parse({key: value})
        other, fresh = cache(p), td.tracking_setting(p)
        assert other is not first and cache(p) is other
        assert (other.radius, other.e0.tolist(), other.limits.tolist()) == (
            fresh.radius,
            fresh.e0.tolist(),
            fresh.limits.tolist(),
        )
    assert set(td.SETTING_KEYS) < set(base)


def test_side_by_side_solves_give_what_one_after_the_other_gives():
    case = get_case("umr-et")
    p = case.parse({})
    s = case.derived(p)
    data = td.tracking_data(s, p, "valid")
    parallel = case.problem(p).solve(data, p)
    problem = td.tracking_problem(s, p, "valid")
    problem.options = ChainOptions(search="grid", scaled_lemma8=True)
    in_turn = problem.solve(data, p)
    assert _design(in_turn) == _design(parallel)


def test_the_chain_refuses_a_setting_of_the_other_form_and_unknown_options():
    case = get_case("et-example")
    p = case.parse({})
    valid = box_problem(SECTION54, "valid", p["x_bar"])
    with pytest.raises(InvalidInput, match="other form"):
        valid.chain(box_data(SECTION54, p, "thesis"), p)
    B, D = SECTION54.B, SECTION54.D
    box = valid.lemma7.polytope
    with pytest.raises(InvalidInput, match="search"):
        Theorem3Problem(SECTION54.A0, B, D, polytope=box, vertices=4, options=ChainOptions(search="golden"))
    with pytest.raises(InvalidInput, match="form"):
        Theorem3Problem(SECTION54.A0, B, D, polytope=box, vertices=4, form="printed")


def test_a_printed_form_chain_without_the_valid_chain_is_not_certified():
    case = get_case("et-example")
    p = case.parse({"form": "thesis", "shift": 0.5})
    problem = box_problem(SECTION54, "thesis", p["x_bar"])
    design = problem.solve(box_data(SECTION54, p, "thesis"), p)
    assert not design.certified and not design.checks["valid form"].passed
