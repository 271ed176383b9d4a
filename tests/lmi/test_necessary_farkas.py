"""The Z-free necessary condition at a point, and Farkas certificates checked with numpy."""

import cvxpy as cp
import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.lmi._farkas import infeasibility_certificate
from ccbook.lmi._necessary import zfree_margin

B = np.array([[1.0], [0.0]])


def test_zfree_margin_is_the_eigenvalue_of_the_decay_form():
    A, K, R = -np.eye(2), np.zeros((1, 2)), np.eye(2)
    # He{−X1} + γ X1 P X1 = (γ − 2) I with X1 = P = I
    assert zfree_margin([A], R, R, K, B, 1.0) == pytest.approx(-1.0)
    assert zfree_margin([A], R, R, K, B, 3.0) == pytest.approx(1.0)
    # the worst vertex counts; the order matters for a non-symmetric X1 A
    assert zfree_margin([A, np.zeros((2, 2))], R, R, K, B, 1.0) == pytest.approx(1.0)
    R2 = np.array([[2.0, 0.5], [0.5, 1.0]])
    A2 = np.array([[0.0, 1.0], [-2.0, -3.0]])
    X1 = np.linalg.inv(R2)
    ax = np.linalg.eigvalsh(A2 @ X1 + X1 @ A2.T + 0.1 * X1 @ R2 @ X1)[-1]
    xa = np.linalg.eigvalsh(X1 @ A2 + A2.T @ X1 + 0.1 * X1 @ R2 @ X1)[-1]
    assert zfree_margin([A2], R2, R2, K, B, 0.1) == pytest.approx(ax)
    assert zfree_margin([A2], R2, R2, K, B, 0.1, order="XA") == pytest.approx(xa)
    with pytest.raises(InvalidInput, match="order"):
        zfree_margin([A], R, R, K, B, 1.0, order="AXA")


def _box_lmi(upper):
    X = cp.Variable((2, 2), symmetric=True)
    return cp.Problem(cp.Maximize(cp.log_det(X)), [X >> np.eye(2), X << upper * np.eye(2)])


def test_farkas_certificate_proves_an_infeasible_lmi_and_not_a_feasible_one():
    cert = infeasibility_certificate(_box_lmi(0.5))  # I ⪯ X ⪯ 0.5 I
    assert cert.proof and cert.b_dot_z < 0 and cert.radius > 1e6
    assert not infeasibility_certificate(_box_lmi(2.0)).proof
