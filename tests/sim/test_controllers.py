"""Saturation, dead-zone, the sector condition of Lemma 3, and the control-law protocol."""

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.sim._controllers import (
    EventTriggered,
    Linear,
    SampleAndHold,
    SaturatedLinear,
    dead_zone,
    saturation,
)


def test_saturation_and_dead_zone():
    u = np.array([[-3.0, 0.5], [0.2, 4.0]])
    np.testing.assert_array_equal(saturation(u, [1.0, 2.0]), [[-1.0, 0.5], [0.2, 2.0]])
    np.testing.assert_array_equal(dead_zone(u, [1.0, 2.0]), [[2.0, 0.0], [0.0, -2.0]])
    with pytest.raises(InvalidInput, match="u_max"):
        saturation(u, 0.0)


def test_lemma3_sector_condition_by_sampling(rng):
    u_max = np.array([1.0, 2.5])
    alpha = rng.normal(scale=4, size=(20000, 2))
    beta = alpha - rng.uniform(-u_max, u_max, size=alpha.shape)  # alpha - beta in U
    phi = dead_zone(alpha, u_max)
    for delta in (np.array([1.0, 1.0]), np.array([0.1, 7.0])):
        assert np.all(np.sum(phi * delta * (phi + beta), axis=1) <= 1e-12)
    # outside the premise (alpha - beta not in U) the inequality can fail
    beta_bad = alpha - 3 * u_max * np.sign(alpha)
    assert np.any(np.sum(dead_zone(alpha, u_max) * (dead_zone(alpha, u_max) + beta_bad), axis=1) > 0)


def test_linear_laws_match_numpy(rng):
    K = rng.normal(size=(2, 3))
    for _ in range(20):
        x = tuple(rng.normal(scale=3, size=3))
        np.testing.assert_allclose(Linear(K)(0.0, x), K @ np.array(x), rtol=1e-12)
        np.testing.assert_allclose(
            SaturatedLinear(K, [1.0, 0.5])(0.0, x), np.clip(K @ np.array(x), [-1, -0.5], [1, 0.5]), rtol=1e-12
        )
    with pytest.raises(InvalidInput, match="u_max"):
        SaturatedLinear(K, [1.0, -1.0])
    with pytest.raises(InvalidInput, match="K"):
        Linear([1.0, 2.0])


class _Counter:
    def __init__(self):
        self.calls = 0

    def reset(self):
        self.calls = 0

    def __call__(self, t, x):
        self.calls += 1
        return (float(self.calls),)


def test_sample_and_hold_updates_every_h():
    law = SampleAndHold(_Counter(), 0.1, p=1)
    law.reset()
    sent = [law(k * 1e-3, (0.0,)) for k in range(1000)]
    assert law.inner.calls == 10
    assert sent[99] == (1.0,) and sent[100] == (2.0,)
    with pytest.raises(InvalidInput, match="h"):
        SampleAndHold(_Counter(), 0.0)


def test_event_trigger_respects_h_min():
    law = EventTriggered(_Counter(), lambda t, x, u: True, h_min=0.05, p=1)
    law.reset()
    times = []
    for k in range(1000):
        law(k * 1e-3, (0.0,))
        if law.updated:
            times.append(k * 1e-3)
    assert np.min(np.diff(times)) >= 0.05 - 1e-12
    assert len(times) == 20
    never = EventTriggered(_Counter(), lambda t, x, u: False, h_min=0.05, p=1)
    never.reset()
    for k in range(100):
        never(k * 1e-3, (0.0,))
    assert never.inner.calls == 1  # only the first value is ever sent
