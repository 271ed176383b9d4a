"""The errors ccbook raises on purpose.

Every error a reader can provoke (a wrong shape, a negative bound, an infeasible LMI) is a
:class:`CcbookError`. Its message names the problem, the argument or case, the offending value and,
where one is known, a hint. Widgets show the message and keep their last good design; the command
line turns :class:`InvalidInput` into exit status 2 and :class:`InfeasibleDesign` into exit status 3.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["CcbookError", "InvalidInput", "InfeasibleDesign", "describe"]


def describe(value: Any) -> str:
    """A short, one-line text for a value in an error message (arrays are abbreviated)."""
    if isinstance(value, np.ndarray) or (isinstance(value, list | tuple) and len(value) > 0):
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return repr(value)
        text = " ".join(np.array2string(arr, precision=4, threshold=12, separator=", ").split())
        return text + f" (shape {arr.shape})" if arr.ndim > 1 else text
    if isinstance(value, float):
        return f"{value:.6g}"
    return repr(value)


class CcbookError(Exception):
    """Base class of every error ccbook raises on purpose."""


class InvalidInput(CcbookError, ValueError):
    """An argument has the wrong shape, type or value.

    Parameters
    ----------
    argument : str
        Name of the argument (or case parameter) at fault.
    value : object
        The value received.
    problem : str
        What is wrong with it, e.g. ``"must be positive"``.
    hint : str, optional
        What to do instead.
    """

    def __init__(self, argument: str, value: Any, problem: str, *, hint: str | None = None):
        self.argument = argument
        self.value = value
        self.problem = problem
        self.hint = hint
        message = f"{argument}: {problem} (got {describe(value)})"
        if hint:
            message += f"; {hint}"
        super().__init__(message)


class InfeasibleDesign(CcbookError):
    """A design problem has no certified solution.

    Raised when the solver reports infeasibility, fails, returns any status other than optimal, or
    returns a point that the numpy re-check rejects.

    Parameters
    ----------
    case : str
        The design or case name, e.g. ``"saturation-demo"``.
    reason : str
        Why there is no design (solver status, or the LMI that failed its re-check).
    params : mapping, optional
        The parameter values the design was attempted with.
    hint : str, optional
        What might make it feasible.
    status : str, optional
        The solver status, when there is one.
    """

    def __init__(
        self,
        case: str,
        reason: str,
        params: Mapping[str, Any] | None = None,
        *,
        hint: str | None = None,
        status: str | None = None,
    ):
        self.case = case
        self.reason = reason
        self.params = dict(params or {})
        self.hint = hint
        self.status = status
        message = f"{case}: no design: {reason}"
        if self.params:
            shown = ", ".join(f"{k}={describe(v)}" for k, v in self.params.items())
            message += f" [{shown}]"
        if hint:
            message += f"; hint: {hint}"
        super().__init__(message)
