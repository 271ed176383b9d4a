"""One documented parameter of a case: its default, meaning, admissible range and Explore control."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput

__all__ = ["Param"]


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
        """Whether this parameter changes anything at the setting ``values`` (see ``active_when``)."""
        if self.active_when is None:
            return True
        key, allowed = self.active_when
        return values.get(key) in allowed

    def when_active(self) -> str:
        """When the parameter matters, in words (empty when it always does)."""
        if self.active_when is None:
            return ""
        key, allowed = self.active_when
        return f"matters only when {key} = " + " or ".join(allowed)

    @property
    def kind(self) -> str:
        """``"choice"``, ``"int"``, ``"vector"`` or ``"float"``."""
        if self.choices is not None:
            return "choice"
        if isinstance(self.default, bool):
            return "bool"
        if isinstance(self.default, int):
            return "int"
        if isinstance(self.default, tuple):
            return "vector"
        return "float"

    def convert(self, raw: Any) -> Any:
        """Parse (from text) and validate one value; raises ``InvalidInput`` naming the key."""
        kind = self.kind
        if kind == "choice":
            if str(raw) not in self.choices:
                raise InvalidInput(self.name, raw, "must be one of " + ", ".join(self.choices))
            return str(raw)
        if kind == "bool":
            if isinstance(raw, bool):
                return raw
            text = str(raw).strip().lower()
            if text not in ("true", "false", "1", "0"):
                raise InvalidInput(self.name, raw, "must be true or false")
            return text in ("true", "1")
        try:
            if kind == "vector":
                parts = raw.split(",") if isinstance(raw, str) else list(raw)
                value = tuple(float(v) for v in parts)
                if len(value) != len(self.default):
                    raise InvalidInput(self.name, raw, f"needs {len(self.default)} comma-separated numbers")
            elif kind == "int":
                value = int(raw) if not isinstance(raw, float) or float(raw).is_integer() else None
                if value is None:
                    raise ValueError
            else:
                value = float(raw)
        except (TypeError, ValueError):
            raise InvalidInput(
                self.name, raw, f"must be {'an integer' if kind == 'int' else 'a number'}"
            ) from None
        for v in np.atleast_1d(value):
            if not np.isfinite(v):
                raise InvalidInput(self.name, raw, "must be finite")
            if self.low is not None and (v < self.low or (v == self.low and not self.closed)):
                raise InvalidInput(self.name, raw, f"must be {'≥' if self.closed else '>'} {self.low:g}")
            if self.high is not None and v >= self.high:
                raise InvalidInput(self.name, raw, f"must be < {self.high:g}")
        return value
