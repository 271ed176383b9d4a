"""Two LMI solves at once (ccbook.lmi._parallel.beside): the serial results, the caller's warning filters."""

import warnings

import cvxpy as cp
import numpy as np
import pytest

from ccbook.errors import InfeasibleDesign
from ccbook.lmi._parallel import beside
from ccbook.lmi._program import Lmi, LmiProgram, he


def _lyapunov_program():
    A = np.array([[-1.0, 2.0], [0.0, -1.0]])
    lmis = [
        Lmi("decay", lambda v: he(v["X"] @ (A + v["a"] * np.eye(2)))),
        Lmi("X>0", lambda v: v["X"] - np.eye(2), strict=False, positive=True),
    ]
    X, a = cp.Variable((2, 2), symmetric=True), cp.Parameter(nonneg=True)
    return LmiProgram("lyap", {"X": X}, {"a": a}, lmis=lmis, objective=lambda v: -cp.trace(v["X"]))


def test_beside_solves_two_programs_as_one_after_the_other_and_restores_the_filters():
    one, two = _lyapunov_program(), _lyapunov_program()
    one.solve({"a": 0.2}), two.solve({"a": 0.4})  # the first solve compiles: compare re-solves
    serial = (one.solve({"a": 0.2}).values["X"], two.solve({"a": 0.4}).values["X"])
    filters = list(warnings.filters)
    both = beside(lambda: one.solve({"a": 0.2}).values["X"], lambda: two.solve({"a": 0.4}).values["X"])
    assert warnings.filters == filters
    np.testing.assert_array_equal(both[0], serial[0])
    np.testing.assert_array_equal(both[1], serial[1])
    with pytest.raises(InfeasibleDesign):  # the worker's exception reaches the caller
        beside(lambda: one.solve({"a": 1.5}), lambda: two.solve({"a": 0.4}))
    with pytest.raises(InfeasibleDesign):  # and the caller's, after the worker has ended
        beside(lambda: one.solve({"a": 0.2}), lambda: two.solve({"a": 1.5}))
    assert warnings.filters == filters
