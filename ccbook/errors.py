"""The errors ccbook raises on purpose.

Every error a reader can provoke (a wrong shape, a negative bound, an infeasible LMI) is a
:class:`CcbookError`. Its message names the problem, the argument or case, the offending value and,
where one is known, a hint. Widgets show the message and keep their last good design; the command
line turns :class:`InvalidInput` into exit status 2 and :class:`InfeasibleDesign` into exit status 3,
and with ``--json`` prints :meth:`CcbookError.to_dict` as a JSON object.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["CcbookError", "InvalidInput", "InfeasibleDesign", "describe", "plain"]


def describe(value: Any) -> str:
    """A short, one-line text for a value in an error message (arrays are abbreviated).

    Numbers read as numbers: a one-element array or list is shown as its element.

    Examples
    --------
    >>> describe(np.array([2.0])), describe(0.1), describe((0.5, 0.0)), describe("x")
    ('2', '0.1', '[0.5, 0]', "'x'")
    """
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, np.ndarray | list | tuple):
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError):
            return _short(repr(value))
        if arr.size == 0 or arr.dtype == object or not np.issubdtype(arr.dtype, np.number):
            return _short(repr(value))
        if arr.size == 1:
            return describe(arr.reshape(()).item())
        if np.iscomplexobj(arr):
            return " ".join(np.array2string(arr, precision=4, threshold=12, separator=", ").split())
        text = np.array2string(
            arr.astype(float), threshold=12, separator=", ", formatter={"float_kind": _number}
        )
        text = " ".join(text.split())
        return text + f" (shape {arr.shape})" if arr.ndim > 1 else text
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float | int):
        return _number(value)
    return _short(repr(value))


def _short(text: str, limit: int = 200) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _number(x: float) -> str:
    return f"{x:.6g}" if isinstance(x, float) else str(x)


def plain(value: Any) -> Any:
    """``value`` as JSON-ready Python data: arrays to lists, numpy scalars to numbers, NaN/±inf to None.

    Examples
    --------
    >>> plain({"a": np.array([1.0, np.nan]), "b": (np.float64(2.0), float("inf"))})
    {'a': [1.0, None], 'b': [2.0, None]}
    """
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, list | tuple | set | frozenset):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, complex):
        return {"real": plain(value.real), "imag": plain(value.imag)}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return repr(value)


class CcbookError(Exception):
    """Base class of every error ccbook raises on purpose."""

    #: the ``kind`` of :meth:`to_dict` (and the command line's JSON error object)
    kind = "error"

    def to_dict(self) -> dict:
        """The error as JSON-ready data: ``kind``, ``message``, ``key``, ``value``, ``allowed``, ``hint``."""
        return {
            "kind": self.kind,
            "message": str(self),
            "key": None,
            "value": None,
            "allowed": None,
            "hint": None,
        }


class InvalidInput(CcbookError, ValueError):
    """An argument has the wrong shape, type or value.

    Parameters
    ----------
    argument : str
        Name of the argument (or case parameter) at fault.
    value : object
        The value received.
    problem : str
        What is wrong with it, e.g. ``"must be positive"``: what is allowed.
    hint : str, optional
        What to do instead.

    Examples
    --------
    >>> str(InvalidInput("u_max", np.array([2.0]), "must be < 1"))
    'u_max = 2: must be < 1'
    """

    kind = "bad_input"

    def __init__(self, argument: str, value: Any, problem: str, *, hint: str | None = None):
        self.argument = argument
        self.value = value
        self.problem = problem
        self.hint = hint
        message = f"{argument} = {describe(value)}: {problem}"
        if hint:
            message += f"; {hint}"
        super().__init__(message)

    def to_dict(self) -> dict:
        """See :meth:`CcbookError.to_dict`; ``allowed`` is the problem text (what the value must be)."""
        return {
            "kind": self.kind,
            "message": str(self),
            "key": self.argument,
            "value": plain(self.value),
            "allowed": self.problem,
            "hint": self.hint,
        }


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

    kind = "infeasible"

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
            shown = ", ".join(f"{k} = {describe(v)}" for k, v in self.params.items())
            message += f" [{shown}]"
        if hint:
            message += f"; hint: {hint}"
        super().__init__(message)

    def to_dict(self) -> dict:
        """See :meth:`CcbookError.to_dict`; ``value`` holds the parameters, ``allowed`` the reason."""
        return {
            "kind": self.kind,
            "message": str(self),
            "key": self.case,
            "value": plain(self.params),
            "allowed": self.reason,
            "hint": self.hint,
            "status": self.status,
        }
