"""Chapter 7's printed Lemma 11 points fail (114a)'s necessary condition and (115); the workbook's pass."""

import pytest

from ccbook.cases import get_case
from ccbook.methods.ism.printed_point import design_zfree_margin, printed_lemma11_checks
from ccbook.sim.unicycle import Lemniscate
from ccbook.sim.unicycle_lpv import umr_lpv
from ccbook.thesis import ch7


@pytest.mark.parametrize("printed, printed_form", [(ch7.LEMNISCATE, 0.206), (ch7.SINE, 0.120)])
def test_printed_points_fail_the_printed_and_the_valid_114a(printed, printed_form):
    b = Lemniscate(0.15).bounds()
    checks = printed_lemma11_checks(printed, umr_lpv((b["v_min"], b["v_max"]), 3.0, 0.8))
    assert checks["(114a) printed, Z-free"].value == pytest.approx(printed_form, abs=5e-4)
    assert checks["(114a) valid, Z-free"].value > 1.0
    assert not any(c.passed for c in checks.values())


def test_115_fails_at_the_printed_numbers_in_both_channels():
    checks = printed_lemma11_checks(ch7.LEMNISCATE)
    assert checks["(115) channel 1"].value == pytest.approx(0.5 + 2.4 - 2.64)
    assert checks["(115) channel 2"].value == pytest.approx(0.5 + 0.56 - 0.831)
    assert "(114a) valid, Z-free" not in checks


def test_the_workbooks_design_passes_the_same_condition():
    case = get_case("umr-lemniscate")
    p = case.parse({})
    d = case.design(p)
    data = case.reference_data(p)
    e1_bar = min(d.scalars["e_radius"] / 3**0.5, p["e1_cap"])
    model = umr_lpv((data["v_min"], data["v_max"]), p["omega_max"], p["d_max"], e1_bar=e1_bar)
    assert d.certified and design_zfree_margin(d, model) < 0
