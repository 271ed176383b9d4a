"""Chapter 8's printed Lemma 7 point fails the Z-free necessary condition of (70a), (70c)."""

import pytest

from ccbook.methods.sampled._tracking_printed import printed_lemma7_checks


def test_printed_lemma7_point_fails_in_both_readings():
    checks = printed_lemma7_checks()
    assert checks["(70a),(70c) He{X1 A_psi}"].value == pytest.approx(5.357, abs=1e-3)
    assert checks["(70a),(70c) He{A_psi X1}"].value == pytest.approx(2.144, abs=1e-3)
    assert not any(c.passed for c in checks.values())


@pytest.mark.parametrize("order", ["XA", "AX"])
def test_no_rounding_of_the_printed_digits_rescues_it(order):
    from ccbook.methods.sampled._tracking_printed import printed_lemma7_rounding

    assert printed_lemma7_rounding(order)[0] > 1.5
