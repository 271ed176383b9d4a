"""Lemma 1 bounds, checked by sampling, and the Metzler test."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ccbook.core._intervals import (
    interval_product_bounds,
    is_metzler,
    neg,
    pos,
    product_bounds,
    require_metzler,
)
from ccbook.errors import InvalidInput

small = st.integers(-30, 30).map(lambda v: v / 10)


def test_positive_and_negative_parts():
    A = np.array([[1.0, -2.0], [0.0, 3.5]])
    np.testing.assert_array_equal(pos(A), [[1, 0], [0, 3.5]])
    np.testing.assert_array_equal(neg(A), [[0, 2], [0, 0]])
    np.testing.assert_array_equal(pos(A) - neg(A), A)


@given(
    arrays(float, (3, 2), elements=small),
    arrays(float, 2, elements=small),
    arrays(float, 2, elements=st.integers(0, 30).map(lambda v: v / 10)),
)
def test_bounds_6_hold_and_are_tight(A, lo, width):
    hi = lo + width
    low, up = product_bounds(A, lo, hi)
    rng = np.random.default_rng(0)
    xs = rng.uniform(lo, hi, size=(300, 2))
    vals = xs @ A.T
    assert np.all(vals >= low - 1e-12) and np.all(vals <= up + 1e-12)
    corners = np.array([[a, b] for a in (lo[0], hi[0]) for b in (lo[1], hi[1])])
    np.testing.assert_allclose((corners @ A.T).min(axis=0), low, atol=1e-12)
    np.testing.assert_allclose((corners @ A.T).max(axis=0), up, atol=1e-12)


@given(
    arrays(float, (2, 3), elements=small),
    arrays(float, (2, 3), elements=st.integers(0, 20).map(lambda v: v / 10)),
    arrays(float, 3, elements=small),
    arrays(float, 3, elements=st.integers(0, 20).map(lambda v: v / 10)),
)
def test_bounds_7_hold_by_sampling(A_lo, A_w, x_lo, x_w):
    A_hi, x_hi = A_lo + A_w, x_lo + x_w
    low, up = interval_product_bounds(A_lo, A_hi, x_lo, x_hi=x_hi)
    rng = np.random.default_rng(1)
    for _ in range(100):
        A = rng.uniform(A_lo, A_hi)
        x = rng.uniform(x_lo, x_hi)
        # the extremes of a bilinear form sit at vertices: test those too
        Av = np.where(rng.random(A.shape) < 0.5, A_lo, A_hi)
        xv = np.where(rng.random(x.shape) < 0.5, x_lo, x_hi)
        for M, v in ((A, x), (Av, xv)):
            assert np.all(M @ v >= low - 1e-12) and np.all(M @ v <= up + 1e-12)


def test_bounds_7_are_not_always_tight():
    low, up = interval_product_bounds([[-1.0]], [[2.0]], [-3.0], x_hi=[1.0])
    assert (low[0], up[0]) == (-7.0, 5.0)  # the true range of a·x is [-6, 3]


def test_interval_input_errors():
    with pytest.raises(InvalidInput, match="x_lo"):
        product_bounds(np.eye(2), [1.0, 0.0], [0.0, 1.0])
    with pytest.raises(InvalidInput, match="NaN"):
        product_bounds(np.eye(2), [np.nan, 0.0], [1.0, 1.0])
    with pytest.raises(InvalidInput, match="A_hi"):
        interval_product_bounds(np.eye(2), np.eye(3), [0, 0], x_hi=[1, 1])


def test_metzler():
    assert is_metzler([[-3.0, 1.0], [0.0, -1.0]])
    assert not is_metzler([[-3.0, -0.1], [0.0, -1.0]])
    with pytest.raises(InvalidInput, match=r"entry \(0, 1\) = -0.1") as info:
        require_metzler("A0", [[-3.0, -0.1], [0.0, -1.0]])
    assert info.value.argument == "A0"
