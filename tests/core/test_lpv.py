"""The convex polytopic description of Assumptions 3 and 6, checked on the thesis's chapter-5 system."""

import numpy as np
import pytest

from ccbook.core._lpv import Scheduling, affine_range, polytopic_model
from ccbook.errors import InvalidInput

E12 = np.array([[0.0, 1.0], [0.0, 0.0]])
E21 = np.array([[0.0, 0.0], [1.0, 0.0]])
A0 = np.array([[-1.0, 1.0], [0.0, -1.0]])


def f_ch5(x):
    x1, x2 = x[..., 0], x[..., 1]
    return np.stack([-x1 + (1 + x1) * x2, (2 * x1 - 1) * x2], axis=-1)


def model_ch5():
    lo1, hi1 = affine_range([1.0, 0.0], [2.0, 1.0])
    lo2, hi2 = affine_range([0.0, 2.0], [2.0, 1.0])
    return polytopic_model(
        A0,
        [
            Scheduling("x1 at (1,2)", E12, lambda x: x[..., 0], lo1, hi1),
            Scheduling("2 x2 at (2,1)", E21, lambda x: 2 * x[..., 1], lo2, hi2),
        ],
    )


def test_reproduces_the_nonlinear_field_on_the_box(rng):
    model = model_ch5()
    x = rng.uniform([-2, -1], [2, 1], size=(2000, 2))
    w = model.weights(x)
    assert np.all(w >= 0) and np.all(w <= 1) and np.allclose(w.sum(axis=1), 1)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", model.matrix(x), x), f_ch5(x), atol=1e-12)


def test_chapter5_vertices_match_the_printed_ones():
    model = model_ch5()
    printed = [
        np.array(m, float)
        for m in ([[0, 2], [2, 0]], [[0, 2], [-2, 0]], [[0, -2], [2, 0]], [[0, -2], [-2, 0]])
    ]
    for P in printed:
        assert any(np.allclose(P, V) for V in model.vertices)
    assert model.a_max() == pytest.approx(2.0)
    assert model.vertex_systems().shape == (4, 2, 2)


def test_bad_input():
    with pytest.raises(InvalidInput, match="Metzler"):
        polytopic_model(
            np.array([[-1.0, -1.0], [0.0, -1.0]]), [Scheduling("t", E12, lambda x: x[..., 0], -1, 1)]
        )
    with pytest.raises(InvalidInput, match="lower < upper"):
        polytopic_model(A0, [Scheduling("t", E12, lambda x: x[..., 0], 1.0, 1.0)])
    with pytest.raises(InvalidInput, match="shape"):
        polytopic_model(A0, [Scheduling("t", np.eye(3), lambda x: x[..., 0], -1.0, 1.0)])
