"""The closed-loop pieces of (35)+(37), computed as stacks, against the per-piece formulas."""

import numpy as np
import pytest

from ccbook.cases import get_case
from ccbook.methods.interval.pieces import _phi_sigma, closed_loop_pieces
from ccbook.methods.interval.predictor import sign_patterns


@pytest.fixture(scope="module")
def case():
    return get_case("ip-example")


@pytest.mark.parametrize("h", [0.2, 0.5])
def test_stacked_pieces_are_the_per_piece_formulas(case, h, rng):
    """closed_loop_pieces, computed as stacks, equals affine_piece and the solve for u piece by piece."""
    sampled = case.sampled(case.parse({"h": h}))
    ip = sampled.ip
    gains = {k: rng.normal(size=(1, 4)) for k in ("K0", "K1", "K2", "S1")}
    gains["S1"] *= 0.01
    pieces = closed_loop_pieces(sampled, gains)
    assert pieces.A.shape == (256, 4, 4)
    j = 0
    for s in sign_patterns(4):
        Ks = gains["K0"] + gains["K1"] * s - gains["K2"] * (1.0 - s)
        for sigma in sign_patterns(4):
            F, H, e, C = sampled.affine_piece(s.astype(bool), sigma.astype(bool))
            PhiS = _phi_sigma(sampled, sigma)
            lhs = np.eye(1) - gains["S1"] @ PhiS @ ip.calB
            K = np.linalg.solve(lhs, Ks + gains["S1"] @ PhiS @ C)
            k = np.linalg.solve(lhs, gains["S1"] @ (sampled.delta_k + PhiS @ ip.delta))
            assert np.array_equal(pieces.s[j], s) and np.array_equal(pieces.sigma[j], sigma)
            np.testing.assert_allclose(pieces.A[j], F + H @ K, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(pieces.e[j], e + H @ k, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(pieces.C[j], C + ip.calB @ K, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(pieces.c0[j], ip.delta + ip.calB @ k, rtol=1e-13, atol=1e-15)
            j += 1
