"""The exact discretisation check (ccbook.methods.sampled._zoh): the grid from powers of one expm."""

import numpy as np
import pytest

from ccbook.methods.sampled._zoh import sampled_check, spectral_radii
from ccbook.sim.plants import EtExamplePlant


def test_sampled_checks_powers_of_one_expm_match_an_expm_per_period(rng):
    """sampled_check's grid radii (powers of exp(MΔ)) equal spectral_radii's one expm per period."""
    verts = [EtExamplePlant.A0 + rng.normal(scale=0.3, size=(2, 2)) for _ in range(3)]
    K = np.array([[-1.0, -2.0]])
    out = sampled_check(verts, EtExamplePlant.B, K, h_bar=0.7, num=25)
    direct = spectral_radii(verts, EtExamplePlant.B, K, periods=out["periods"])
    np.testing.assert_allclose(out["radii"], direct, rtol=1e-12, atol=1e-13)
    assert out["worst"] == pytest.approx(direct.max(), abs=1e-12)
