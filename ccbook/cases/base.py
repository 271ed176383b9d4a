"""The parameter description and the common interface of every case."""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from typing import Any

from ccbook.cases.param import Param
from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design

__all__ = ["Param", "Case"]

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
