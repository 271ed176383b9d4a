"""Chapter 7's printed Lemma 11 points fail (114a)'s necessary condition and (115); the workbook's pass."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.methods.ism._printed_point import design_zfree_margin, printed_lemma11_checks
from ccbook.sim._unicycle import Lemniscate
from ccbook.sim._unicycle_lpv import umr_lpv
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


def test_rounding_decides_the_lemniscate_but_not_the_sine():
    from ccbook.lmi._necessary import zfree_margin
    from ccbook.methods.ism._law import projector, sliding_matrix
    from ccbook.methods.ism._printed_point import printed_lemma11_rounding
    from ccbook.sim._unicycle import B

    value, (R, P, K) = printed_lemma11_rounding(ch7.LEMNISCATE)
    assert value < 0  # some rounding of the printed digits satisfies the condition
    assert np.abs(R - ch7.LEMNISCATE["R"]).max() <= 0.005 + 1e-12 and np.allclose(R, R.T)
    assert (
        np.abs(P - ch7.LEMNISCATE["P"]).max() <= 0.005 + 1e-12
        and np.abs(K - ch7.LEMNISCATE["K"]).max() <= 5e-5 + 1e-12
    )
    shift = ch7.printed_vertex(ch7.A0, ch7.BOUNDS["A2_max"], projector(B, sliding_matrix(B)))
    assert zfree_margin([shift], R, P, K, B, 0.3) == pytest.approx(value)
    assert printed_lemma11_rounding(ch7.SINE)[0] > 0.02  # none found for the sine


@pytest.mark.parametrize("printed", [ch7.LEMNISCATE, ch7.SINE], ids=["lemniscate", "sine"])
def test_no_z_and_delta_satisfy_the_printed_114a_at_the_printed_or_the_rounded_point(printed):
    from ccbook.methods.ism._printed_point import printed_lemma11_full, printed_lemma11_rounding

    assert printed_lemma11_full(printed).proof
    assert printed_lemma11_full(printed, printed_lemma11_rounding(printed)[1]).proof


def test_the_full_check_finds_no_certificate_where_a_solution_exists():
    from scipy.linalg import solve_continuous_lyapunov

    from ccbook.methods.ism._printed_point import printed_lemma11_full
    from ccbook.sim._unicycle import B

    A = ch7.A0 + ch7.BOUNDS["A2_max"] * np.diag([0.0, 0.0, 1.0])  # the printed A0 + A_max Γ
    K = np.array([[-10.0, 0.0, -10.0], [0.0, -10.0, 0.0]])
    X1 = solve_continuous_lyapunov(A + B @ K, -np.eye(3))  # ψ = −I; Z = Y, δ̄ small then solve (114a)
    R = np.linalg.inv(X1)
    loose = dict(ch7.LEMNISCATE, u0max=(1e3, 1e3))
    assert not printed_lemma11_full(loose, (R, 0.1 * R, K)).proof
