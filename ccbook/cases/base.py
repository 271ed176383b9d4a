"""The parameter description and the common interface of every case."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design

__all__ = ["Param", "Case"]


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


class Case:
    """The interface every thesis example implements.

    Subclasses set the class attributes and implement :meth:`design`, :meth:`simulate`,
    :meth:`figures` and the Explore-panel trio :meth:`explore_compute`, :meth:`explore_figure`,
    :meth:`explore_render`.
    """

    name: str = ""
    chapter: int = 0
    title: str = ""
    params: tuple[Param, ...] = ()
    forms: tuple[str, ...] = ("valid",)
    controllers: tuple[str, ...] = ()
    #: slider settings the benchmark alternates between (overrides of the defaults)
    bench_settings: tuple[Mapping[str, Any], ...] = ({},)
    #: speed targets set by the issues, key of the bench row → milliseconds (or a ratio)
    bench_targets: Mapping[str, float] = {}
    #: the Explore panel's feasibility map, or None: ``x``, ``y`` (parameter names), ``x_values``,
    #: ``y_values`` and ``ignore`` (parameters that change no design, so the map is kept when they move)
    explore_map: Mapping[str, Any] | None = None
    #: size of the Explore panel's figure in inches (at most 8.4 wide: 840 px at 100 dpi)
    explore_figsize: tuple[float, float] = (8.4, 3.6)
    #: toggles (besides the sliders) whose other choices the panel tries when it looks for a hint
    hint_toggles: tuple[str, ...] = ()

    def param(self, key: str) -> Param:
        """The parameter called ``key``; ``InvalidInput`` listing the keys otherwise."""
        for p in self.params:
            if p.name == key:
                return p
        raise InvalidInput(
            "key",
            key,
            f"is not a parameter of case {self.name}",
            hint="keys: " + ", ".join(p.name for p in self.params),
        )

    def defaults(self) -> dict[str, Any]:
        """Every parameter at its default."""
        return {p.name: p.default for p in self.params}

    def parse(self, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The defaults updated with validated ``overrides`` (text or values)."""
        values = self.defaults()
        for key, raw in (overrides or {}).items():
            values[key] = self.param(key).convert(raw)
        self.validate(values)
        return values

    def validate(self, params: Mapping[str, Any]) -> None:
        """Checks that involve several parameters (override when needed)."""

    def check_form(self, form: str | None) -> str:
        """The form to use: the first of ``forms`` by default; ``InvalidInput`` if unknown."""
        if form is None:
            return self.forms[0]
        if form not in self.forms:
            raise InvalidInput("form", form, f"case {self.name} has forms: " + ", ".join(self.forms))
        return form

    def check_controller(self, controller: str | None) -> str:
        """The controller name to use (the first by default)."""
        if controller is None:
            return self.controllers[0]
        if controller not in self.controllers:
            raise InvalidInput(
                "controller", controller, f"case {self.name} has controllers: " + ", ".join(self.controllers)
            )
        return controller

    # The methods below are the case-specific part.
    def design(self, params: Mapping[str, Any], form: str | None = None, solver: str = "CLARABEL") -> Design:
        """Solve (re-solving the compiled problem held by this instance)."""
        raise NotImplementedError

    def rebuild(self, params: Mapping[str, Any], form: str | None = None, solver: str = "CLARABEL") -> Design:
        """Build the design problem from scratch and solve it (what re-solving avoids)."""
        raise NotImplementedError

    def simulate(
        self, params: Mapping[str, Any], controller: str | None = None, design: Design | None = None
    ):
        """Return ``(trajectory, metrics)`` for one controller."""
        raise NotImplementedError

    def figures(self, params: Mapping[str, Any] | None = None) -> dict:
        """Every figure of this case, name → matplotlib Figure (Agg canvas)."""
        raise NotImplementedError

    def explore_compute(self, params: Mapping[str, Any]):
        """Everything an Explore panel draws for ``params``; raises a ccbook error if infeasible.

        Returns a dict with at least ``"design"`` (the :class:`Design` whose ``solve_time`` the
        status line reports) and ``"params"``.
        """
        raise NotImplementedError

    def explore_figure(self, fig, params: Mapping[str, Any]):
        """Draw the panel's static parts on ``fig``; returns the artists to update."""
        raise NotImplementedError

    def explore_render(self, artists, result) -> str:
        """Update ``artists`` in place from ``result``; returns the status text."""
        raise NotImplementedError

    def explore_summary(self, params: Mapping[str, Any]) -> str:
        """HTML shown under the status line of the Explore panel (for any setting, feasible or not)."""
        return ""

    def bench_extra(self, settings: Sequence[Mapping[str, Any]], runs: int) -> dict[str, float]:
        """Case-specific speed figures for ``python -m ccbook bench`` (e.g. one MPC step)."""
        return {}

    def slider_params(self) -> Sequence[Param]:
        """The parameters that get a slider (or a toggle for choices)."""
        return [p for p in self.params if p.slider is not None or p.toggle]
