"""Every chapter 6, 7 and 8 number the README's findings state, computed and compared with the README text.

Each claim is a phrase of the README with one number left open; the test computes the number with the code
the notebooks run, formats it as the README does and requires the phrase in the chapter's paragraph.
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.methods.ism._printed_point import printed_lemma11_checks, printed_lemma11_rounding
from ccbook.methods.sampled._tracking_printed import printed_lemma7_checks
from ccbook.thesis import ch7

README = (Path(__file__).parent.parent / "README.md").read_text()


def _section(title: str) -> str:
    """The README's findings paragraph ``- **title**`` up to the next bullet, lines joined."""
    match = re.search(rf"^- \*\*{re.escape(title)}\*\*(.*?)(?=^- \*\*|\Z)", README, re.S | re.M)
    assert match, f"README has no paragraph {title!r}"
    return " ".join(line.strip() for line in match.group(1).splitlines())


def _states(section: str, phrase: str, value: str) -> bool:
    return phrase.format(value) in _section(section)


def _unstated(section: str, claims) -> list:
    """The (phrase, value) claims the README's paragraph ``section`` does not state."""
    return [(phrase, value) for phrase, value in claims if not _states(section, phrase, value)]


@pytest.fixture(scope="module")
def ch8_runs():
    case = get_case("umr-et")
    p = case.parse({})
    d = case.design(p)
    e0 = case.initial_error(p)
    p_out = case.parse(dict(p, pose0=case.outside_start))
    d_out = case.design(p_out)
    e_out = case.initial_error(p_out)
    p_th = case.parse(dict(p, **case.thesis_start()))
    return {
        "h_bar": d.scalars["h_bar"],
        "level": float(e0 @ d.matrices["P"] @ e0),
        "level_out": float(e_out @ d_out.matrices["P"] @ e_out),
        "default": case.simulate(p, "switched", d)[1],
        "fast": case.simulate(p, "every-h_min", d)[1],
        "outside": case.simulate(p_out, "switched", d_out)[1],
        "thesis": case.simulate(p_th, "switched", case.printed_design(p_th))[1],
    }


def test_the_phrase_check_can_fail():
    assert _states("Chapter 8.", "Lemma 9 certifies h̄ = {} s", "0.061")
    assert not _states("Chapter 8.", "Lemma 9 certifies h̄ = {} s", "0.064")


def test_chapter_8_numbers(ch8_runs):
    r = ch8_runs
    claims = [
        ("Lemma 9 certifies h̄ = {} s (not 0.2)", f"{r['h_bar']:.3f}"),
        ("inside ℰ(P) (e(0)ᵀPe(0) = {})", f"{r['level']:.2f}"),
        ("never acts: {} event-triggered", str(r["default"]["update_counts"]["event"])),
        ("event-triggered and {} periodic updates in a lap", str(r["default"]["update_counts"]["periodic"])),
        ("against {} at 1 kHz", f"{r['fast']['updates']:,}".replace(",", " ")),
        ("e(0)ᵀPe(0) = {}) rule (73)", f"{r['level_out']:.2f}"),
        ("rule (73) sends {} updates", str(r["outside"]["update_counts"]["event"])),
        ("then the periodic law {}, never", str(r["outside"]["update_counts"]["periodic"])),
        ("(not certified) send {} event-triggered", str(r["thesis"]["update_counts"]["event"])),
        ("event-triggered and {} periodic updates.", str(r["thesis"]["update_counts"]["periodic"])),
    ]
    checks = printed_lemma7_checks()
    claims += [
        ("λ_max = {} with He{{X1A_ψ}}", f"{checks['(70a),(70c) He{X1 A_psi}'].value:+.3f}"),
        ("printed, {} with He{{A_ψX1}}", f"{checks['(70a),(70c) He{A_psi X1}'].value:+.3f}"),
    ]
    wrong = _unstated("Chapter 8.", claims)
    assert not wrong, f"README chapter 8 states other numbers than the code computes: {wrong}"
    assert r["level"] <= 1 < r["level_out"] and r["outside"]["update_counts"]["event"] > 0


def test_chapter_7_numbers():
    lem, sine = (printed_lemma11_checks(pr) for pr in (ch7.LEMNISCATE, ch7.SINE))
    kappa, u_i = ch7.LEMNISCATE["kappa"], ch7.LEMNISCATE["u_Imax"]
    case = get_case("umr-lemniscate")
    p = case.parse({})
    off = np.asarray(p["pose0"]) - np.asarray(case.reference(p)(0.0)[:3])
    claims = [
        ("λ_max = {} (lemniscate)", f"{lem['(114a) printed, Z-free'].value:+.3f}"),
        ("and {} (sine)", f"{sine['(114a) printed, Z-free'].value:+.3f}"),
        (
            "satisfies that condition (λ_max = {})",
            f"{printed_lemma11_rounding(ch7.LEMNISCATE)[0]:.3f}".replace("-", "−"),
        ),
        ("κ + F_1max = {} > u_I1max", f"{kappa + ch7.BOUNDS['F1_max']:.1f}"),
        ("u_I1max = {},", f"{u_i[0]:.2f}"),
        ("κ + F_2max = {} >", f"{kappa + ch7.BOUNDS['F2_max']:.2f}"),
        ("u_I2max = {}.", f"{u_i[1]:.3f}"),
        ("a start {} mm", f"{1e3 * math.hypot(*off[:2]):.1f}"),
        ("mm and {}° off the reference", f"{math.degrees(abs(off[2])):.2f}"),
        ("the sine's hallway |y| ≤ {} instead", f"{get_case('umr-sine').parse({})['y_wall']:g}"),
    ]
    wrong = _unstated("Chapter 7.", claims)
    assert not wrong, f"README chapter 7 states other numbers than the code computes: {wrong}"
    assert lem["(115) channel 1"].value > 0 and lem["(115) channel 2"].value > 0


def test_tables_numbers():
    sine = get_case("umr-sine")
    start = np.asarray(ch7.SINE["pose0"][:2])
    ref0 = np.asarray(sine.reference(sine.parse({}))(0.0)[:2])
    claims = [
        ("Table 3's maximum {} m is |e_x(0)|", f"{ch7.TABLES['sine']['e_xy'][0]:g}"),
        ("not the {} m distance", f"{np.hypot(*(start - ref0)):.3f}"),
    ]
    wrong = _unstated("Tables 2–4", claims)
    assert not wrong, wrong
    assert math.isclose(ch7.TABLES["sine"]["e_xy"][0], abs(start[0] - ref0[0]))


def test_chapter_6_numbers():
    from ccbook.cases.omr._printed import decay_bound, printed_rows
    from ccbook.thesis import ch6

    case = get_case("omr")
    p = case.parse({})
    table = {(r["group"], r["form"]): r for r in printed_rows(case, p)}
    d_xy = case.designer(p, "xy", "valid")
    X1 = np.linalg.inv(ch6.PRINTED["xy"]["R"])
    he = d_xy.Abar @ X1 + d_xy.Bbar @ (ch6.PRINTED["xy"]["K"] @ X1)
    decay = decay_bound(case, p, "xy", ch6.PRINTED["xy"]["gamma"])
    eq90 = case.design(p)
    eq91 = case.design(case.parse({"coriolis": "eq91"}))
    printed_alpha = case.design(case.parse({"alpha_xy": 60.0}))
    claims = [
        ("z(0)ᵀRz(0) = {} for x/y", f"{table[('xy', 'thesis')]['z0_level']:.2f}"),
        ("{} for θ)", f"{table[('theta', 'thesis')]['z0_level']:.2f}"),
        ("alone has eigenvalue {})", f"{np.linalg.eigvalsh(he + he.T)[-1]:+.1f}"),
        ("|q(0)|; {} >", f"{decay['needed']:.2f}"),
        ("> {}),", f"{decay['available']:.2f}"),
        ("the bound needed on the safe sets is {} N", f"{eq90.checks['coriolis_bound'].value:.1f}"),
        ("({} N under (91))", f"{eq91.checks['coriolis_bound'].value:.1f}"),
        ("(ρ reaches {} >", f"{printed_alpha.checks['xy: (20)'].value:.1f}"),
        ("τ_Imax = {})", f"{p['tau_Imax_xy']:.1f}"),
    ]
    wrong = _unstated("Chapter 6.", claims)
    assert not wrong, f"README chapter 6 states other numbers than the code computes: {wrong}"
    assert decay["excluded"] and not printed_alpha.checks["xy: (20)"].passed and eq90.certified
