"""One documented parameter of a case: its default, meaning, admissible range and slider.

:meth:`Param.convert` is the one place where a value from ``--set KEY=VALUE``, a slider or a Python
mapping is read and checked. Text is read strictly (ASCII decimal literals only), every number must
be finite, in the parameter's range and at most ``ccbook.limits.MAX_MAGNITUDE`` in absolute value.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.limits import MAX_MAGNITUDE

__all__ = ["Param"]

#: ASCII decimal literals only (``float`` alone would accept ``1_0``, full-width digits and ``nan``).
_FLOAT = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
_INT = re.compile(r"[+-]?[0-9]+", re.ASCII)


@dataclass(frozen=True)
class Param:
    """One documented parameter of a case.

    Attributes
    ----------
    name : str
        Key used by ``--set KEY=VALUE``, sliders and ``Case.parse``.
    default : float, int, str or tuple of float
    doc : str
        Meaning and unit.
    low, high : float, optional
        Admissible open interval (low < value < high); ``closed=True`` admits ``value == low``.
    closed : bool
        Whether ``low`` itself is admitted (low ≤ value < high).
    choices : tuple of str, optional
        For text parameters.
    slider : (min, max, step), optional
        Range of the Explore-panel slider; the parameter gets no slider when omitted.
    toggle : bool
        A choice parameter shown as toggle buttons in the Explore panel.
    active_when : (str, tuple of str), optional
        ``(key, values)``: the parameter matters only when parameter ``key`` takes one of ``values``
        (e.g. τ only for the continuous ISM); the Explore panel disables its slider otherwise and says
        when it matters in the tooltip.
    """

    name: str
    default: Any
    doc: str
    low: float | None = None
    high: float | None = None
    closed: bool = False
    choices: tuple[str, ...] | None = None
    slider: tuple[float, float, float] | None = None
    toggle: bool = False
    active_when: tuple[str, tuple[str, ...]] | None = None

    def is_active(self, values: Mapping[str, Any]) -> bool:
        """Whether this parameter changes anything at the setting ``values`` (see ``active_when``).

        Parameters
        ----------
        values : mapping
            The case's values by name.

        Returns
        -------
        bool
        """
        if self.active_when is None:
            return True
        key, allowed = self.active_when
        return values.get(key) in allowed

    def when_active(self) -> str:
        """When the parameter matters, in words (empty when it always does).

        Returns
        -------
        str
        """
        if self.active_when is None:
            return ""
        key, allowed = self.active_when
        return f"matters only when {key} = " + " or ".join(allowed)

    @property
    def kind(self) -> str:
        """``"choice"``, ``"bool"``, ``"int"``, ``"vector"`` or ``"float"``."""
        if self.choices is not None:
            return "choice"
        if isinstance(self.default, bool):
            return "bool"
        if isinstance(self.default, int):
            return "int"
        if isinstance(self.default, tuple):
            return "vector"
        return "float"

    def allowed(self) -> str:
        """What a value must be, in words (the ``allowed`` of an error).

        Returns
        -------
        str
        """
        kind = self.kind
        if kind == "choice":
            return "one of " + ", ".join(self.choices)
        if kind == "bool":
            return "true or false"
        what = {"int": "an integer", "float": "a number"}.get(kind)
        what = what or f"{len(self.default)} comma-separated numbers"
        bounds = []
        if self.low is not None:
            bounds.append(f"{'≥' if self.closed else '>'} {self.low:g}")
        if self.high is not None:
            bounds.append(f"< {self.high:g}")
        bounds.append(f"at most {MAX_MAGNITUDE:g} in absolute value")
        return f"{what} ({', '.join(bounds)}; ASCII decimal literals)"

    def to_dict(self) -> dict:
        """The parameter for ``cases --json``: type, default, doc, range and slider.

        Returns
        -------
        dict
        """
        return {
            "type": self.kind,
            "default": list(self.default) if isinstance(self.default, tuple) else self.default,
            "doc": self.doc,
            "range": {"low": self.low, "high": self.high, "closed": self.closed},
            "choices": list(self.choices) if self.choices is not None else None,
            "slider": None if self.slider is None else dict(zip(("min", "max", "step"), self.slider)),
            "allowed": self.allowed(),
        }

    def convert(self, raw: Any) -> Any:
        """Parse (from text) and validate one value; raises ``InvalidInput`` naming the key.

        Text is read strictly: numbers are ASCII decimal literals (``2``, ``-0.5``, ``1e-3``; no
        ``1_0``, no full-width digits, no ``nan`` or ``inf``), vectors are comma-separated numbers,
        booleans are ``true``/``false``/``1``/``0``. Every number must be finite, inside the
        parameter's range and at most ``MAX_MAGNITUDE`` in absolute value.

        Parameters
        ----------
        raw : str or value
            Text (as ``--set`` gives it) or a value.

        Returns
        -------
        float, int, str, bool or tuple of float
            The value, of the default's type.
        """
        if self.kind == "choice":
            return self._choice(raw)
        if self.kind == "bool":
            return self._bool(raw)
        value = self._vector(raw) if self.kind == "vector" else self._number(raw, raw)
        self._check_range(value, raw)
        return value

    def _choice(self, raw: Any) -> str:
        if not isinstance(raw, str) or raw not in self.choices:
            raise InvalidInput(self.name, raw, "must be one of " + ", ".join(self.choices))
        return raw

    def _bool(self, raw: Any) -> bool:
        if isinstance(raw, bool | np.bool_):
            return bool(raw)
        text = raw.strip().lower() if isinstance(raw, str) else None
        if text not in ("true", "false", "1", "0"):
            raise InvalidInput(self.name, raw, "must be true or false")
        return text in ("true", "1")

    def _vector(self, raw: Any) -> tuple:
        parts = raw.split(",") if isinstance(raw, str) else _items(raw)
        if parts is None or len(parts) != len(self.default):
            raise InvalidInput(self.name, raw, f"needs {len(self.default)} comma-separated numbers")
        return tuple(self._number(v, raw) for v in parts)

    def _check_range(self, value: Any, raw: Any) -> None:
        """Every number of ``value`` inside [low, high) (low excluded unless ``closed``)."""
        for v in np.atleast_1d(value):
            if self.low is not None and (v < self.low or (v == self.low and not self.closed)):
                raise InvalidInput(self.name, raw, f"must be {'≥' if self.closed else '>'} {self.low:g}")
            if self.high is not None and v >= self.high:
                raise InvalidInput(self.name, raw, f"must be < {self.high:g}")

    def _number(self, item: Any, raw: Any) -> float | int:
        """One number of this parameter (an int for ``kind == "int"``), finite and not too large."""
        integer = self.kind == "int"
        what = "an integer" if integer else "a number"
        if isinstance(item, str):
            text = item.strip()
            if not (_INT if integer else _FLOAT).fullmatch(text):
                hint = None if integer else "write ASCII decimal numbers such as 2, -0.5 or 1e-3"
                raise InvalidInput(self.name, raw, f"must be {what}", hint=hint)
            if integer and len(text.lstrip("+-").lstrip("0")) > 15:  # before int(): no 5,000-digit parse
                raise InvalidInput(self.name, raw, f"must be at most {MAX_MAGNITUDE:g} in absolute value")
            value = int(text) if integer else float(text)
        elif isinstance(item, bool | np.bool_) or not isinstance(
            item, int | float | np.integer | np.floating
        ):
            raise InvalidInput(self.name, raw, f"must be {what}")
        elif integer:
            if not (np.isfinite(item) and float(item).is_integer()):
                raise InvalidInput(self.name, raw, "must be an integer")
            value = int(item)
        else:
            value = float(item)
        if not np.isfinite(value):
            raise InvalidInput(self.name, raw, "must be finite")
        if abs(value) > MAX_MAGNITUDE:
            raise InvalidInput(
                self.name,
                raw,
                f"must be at most {MAX_MAGNITUDE:g} in absolute value",
                hint="larger numbers make the LMIs ill-scaled (see 'Limits and errors' in the README)",
            )
        return value


def _items(raw: Any) -> list | None:
    """The elements of a non-text sequence or 1-D array, or None."""
    if isinstance(raw, np.ndarray):
        return list(raw) if raw.ndim == 1 else None
    if isinstance(raw, list | tuple):
        return list(raw)
    return None
