"""The parameter description and the common interface of every case."""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput
from ccbook.limits import MAX_MAGNITUDE
from ccbook.lmi.record import Design

__all__ = ["Param", "Case"]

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
    choices : tuple of str, optional
        For text parameters.
    slider : (min, max, step), optional
        Range of the Explore-panel slider; the parameter gets no slider when omitted.
    toggle : bool
        A choice parameter shown as toggle buttons in the Explore panel.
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
        """What a value must be, in words (the ``allowed`` of an error)."""
        kind = self.kind
        if kind == "choice":
            return "one of " + ", ".join(self.choices)
        if kind == "bool":
            return "true or false"
        what = {"int": "an integer", "float": "a number"}.get(
            kind, f"{len(self.default)} comma-separated numbers"
        )
        bounds = []
        if self.low is not None:
            bounds.append(f"{'≥' if self.closed else '>'} {self.low:g}")
        if self.high is not None:
            bounds.append(f"< {self.high:g}")
        bounds.append(f"at most {MAX_MAGNITUDE:g} in absolute value")
        return f"{what} ({', '.join(bounds)}; ASCII decimal literals)"

    def to_dict(self) -> dict:
        """The parameter for ``cases --json``: type, default, doc, range and slider."""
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
        """
        kind = self.kind
        if kind == "choice":
            if not isinstance(raw, str) or raw not in self.choices:
                raise InvalidInput(self.name, raw, "must be one of " + ", ".join(self.choices))
            return raw
        if kind == "bool":
            if isinstance(raw, bool | np.bool_):
                return bool(raw)
            text = raw.strip().lower() if isinstance(raw, str) else None
            if text not in ("true", "false", "1", "0"):
                raise InvalidInput(self.name, raw, "must be true or false")
            return text in ("true", "1")
        if kind == "vector":
            parts = raw.split(",") if isinstance(raw, str) else _items(raw)
            if parts is None or len(parts) != len(self.default):
                raise InvalidInput(self.name, raw, f"needs {len(self.default)} comma-separated numbers")
            value = tuple(self._number(v, raw) for v in parts)
        else:
            value = self._number(raw, raw)
        for v in np.atleast_1d(value):
            if self.low is not None and (v < self.low or (v == self.low and not self.closed)):
                raise InvalidInput(self.name, raw, f"must be {'≥' if self.closed else '>'} {self.low:g}")
            if self.high is not None and v >= self.high:
                raise InvalidInput(self.name, raw, f"must be < {self.high:g}")
        return value

    def _number(self, item: Any, raw: Any) -> float | int:
        """One number of this parameter (an int for ``kind == "int"``), finite and not too large."""
        integer = self.kind == "int"
        what = "an integer" if integer else "a number"
        if isinstance(item, str):
            text = item.strip()
            if not (_INT if integer else _FLOAT).fullmatch(text):
                hint = None if integer else "write ASCII decimal numbers such as 2, -0.5 or 1e-3"
                raise InvalidInput(self.name, raw, f"must be {what}", hint=hint)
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


_ENTRY_POINTS = ("design", "rebuild", "simulate", "explore_compute")


def _checked(method):
    """``method(self, params, ...)`` with ``params`` parsed and a ``design=`` keyword checked first."""

    @functools.wraps(method)
    def wrapper(self, params=None, *args, **kwargs):
        params = self.parse(params)
        if kwargs.get("design") is not None:
            kwargs["design"] = self.check_design(kwargs["design"])
        elif method.__name__ == "simulate" and len(args) >= 2 and args[1] is not None:
            args = (args[0], self.check_design(args[1]), *args[2:])
        return method(self, params, *args, **kwargs)

    wrapper._checks_params = True
    return wrapper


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
    #: the ``Design.name`` values this case's designs carry (default: the case name)
    design_names: tuple[str, ...] = ()

    def __init_subclass__(cls, **kwargs):
        """Every entry point a case defines parses its ``params`` and checks a ``design`` it is given.

        ``design``, ``rebuild``, ``simulate`` and ``explore_compute`` are wrapped so that a raw or
        partial mapping (``case.design({"u_max": 1})``) is validated exactly like ``--set`` values, and
        a design of another case is refused, before any work starts.
        """
        super().__init_subclass__(**kwargs)
        for name in _ENTRY_POINTS:
            method = cls.__dict__.get(name)
            if method is not None and not getattr(method, "_checks_params", False):
                setattr(cls, name, _checked(method))

    def check_design(self, design: Any) -> Design | None:
        """``design`` if it is a :class:`Design` of this case (or None); ``InvalidInput`` otherwise."""
        if design is None:
            return None
        names = self.design_names or (self.name,)
        if not isinstance(design, Design):
            raise InvalidInput("design", design, f"must be a Design of case {self.name}")
        if design.name not in names:
            raise InvalidInput(
                "design",
                design.name,
                f"is a design of {design.name!r}; case {self.name} needs one of its own ({', '.join(names)})",
                hint=f"make it with get_case({self.name!r}).design(params)",
            )
        return design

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
        """The defaults updated with validated ``overrides`` (text or values).

        Parsing a parsed setting returns it unchanged, so every entry point can parse what it gets.

        Raises
        ------
        InvalidInput
            ``overrides`` is not a mapping, a key is unknown, or a value is not admissible.
        """
        if overrides is None:
            overrides = {}
        if not isinstance(overrides, Mapping):
            raise InvalidInput(
                "params",
                overrides,
                "must be a mapping of parameter name to value",
                hint=f"e.g. case.parse({{'{self.params[0].name}': {self.params[0].default!r}}})",
            )
        values = self.defaults()
        for key, raw in overrides.items():
            if not isinstance(key, str):
                raise InvalidInput("key", key, "must be text: a parameter name")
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
