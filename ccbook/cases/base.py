"""The parameter description and the one protocol every case implements.

The protocol (the same arguments, in the same order, in every case):

- ``design(params, form=None, solver=...)`` → :class:`Design`, re-solving the compiled problem that
  ``problem(params, form)`` keeps on the instance; ``rebuild`` builds it again first;
- ``controller(design, params, name=None)`` → a control law (the controller protocol of ``ccbook.sim``);
- ``run(design, params, x0=None, *, controller=None, disturbance=None)`` → one ``Trajectory``;
- ``simulate(params, controller=None, design=None)`` → ``(Trajectory, metrics)`` for the command line.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from typing import Any

from ccbook.cases.param import Param
from ccbook.errors import InvalidInput
from ccbook.limits import check_steps
from ccbook.lmi.record import Design
from ccbook.loops import simulate
from ccbook.sim.engine import Trajectory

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

    Falsification hook: ``falsify_model(params, design)`` → :class:`ccbook.sim.batch.BatchModel` (ℰ(R),
    boundary ``starts``, constraints, u_max, D, w_max, vectorised ``rhs`` and ``controller(runs)``, the
    parameter extremes, dt, h_min); :mod:`ccbook.studies.falsification` attacks any case that defines it.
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
    #: ``y_values``
    explore_map: Mapping[str, Any] | None = None
    #: size of the Explore panel's figure in inches (at most 8.4 wide: 840 px at 100 dpi)
    explore_figsize: tuple[float, float] = (8.4, 3.6)
    #: toggles (besides the sliders) whose other choices the panel tries when it looks for a hint
    hint_toggles: tuple[str, ...] = ()
    #: parameters that change the simulation but no design: the panel's hints do not try them and its
    #: feasibility map is kept when they move
    design_free: tuple[str, ...] = ()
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
        if "t_final" in values and "dt" in values:  # bounded before any design or run starts
            check_steps(values["t_final"], values["dt"])
            if "h" in values:
                check_steps(values["t_final"], values["h"], "h")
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

    # Compiled problems: one cache per instance, keyed by the form and the structural parameters.
    def compiled(self, key: tuple, build, fresh: bool = False):
        """What ``build()`` made for ``key`` on this instance (built once; ``fresh``: build, keep nothing)."""
        if fresh:
            return build()
        cache = self.__dict__.setdefault("_compiled", {})
        if key not in cache:
            cache[key] = build()
        return cache[key]

    def resolve_form(self, params: Mapping[str, Any], form: str | None = None) -> str:
        """An explicit ``form`` wins, then the ``form`` parameter (the Explore toggle), then the first."""
        return self.check_form(form if form is not None else params.get("form"))

    def problem(self, params: Mapping[str, Any], form: str | None = None, fresh: bool = False):
        """The compiled design problem of this form and structural setting (kept on the instance)."""
        form = self.resolve_form(params, form)
        key = ("problem", form, *self.problem_key(params))
        return self.compiled(key, lambda: self.build_problem(params, form), fresh)

    @_checked
    def design(self, params: Mapping[str, Any], form: str | None = None, solver: str = "CLARABEL") -> Design:
        """Solve (re-solving the compiled problem held by this instance)."""
        form = self.resolve_form(params, form)
        return self.solve_problem(self.problem(params, form), params, form=form, solver=solver)

    @_checked
    def rebuild(self, params: Mapping[str, Any], form: str | None = None, solver: str = "CLARABEL") -> Design:
        """Build the design problem from scratch and solve it (what re-solving avoids)."""
        form = self.resolve_form(params, form)
        return self.solve_problem(self.problem(params, form, fresh=True), params, form=form, solver=solver)

    def run(
        self, design: Design, params: Mapping[str, Any], x0=None, *, controller=None, disturbance=None
    ) -> Trajectory:
        """One closed-loop run of the case's plant.

        Parameters
        ----------
        design : Design
        params : mapping
            Parsed parameters (``t_final`` and ``dt`` set the run).
        x0 : array_like, optional
            Initial state (default: the parameter named by ``start``).
        controller : str or control law, optional
            A name of ``controllers`` (default: the case's default) or a law built by
            :meth:`controller` (to read its log after the run).
        disturbance : optional
            A disturbance object (default: :meth:`disturbance`).
        """
        law = controller
        if law is None or isinstance(law, str):
            law = self.controller(design, params, law)
        w = self.disturbance(params, design) if disturbance is None else disturbance
        start = params[self.start] if x0 is None else x0
        return simulate(
            self.plant(params), law, start, t_final=params["t_final"], dt=params["dt"], disturbance=w
        )

    # The methods below are the case-specific part.
    #: the parameter holding the initial state of :meth:`run`
    start: str = "x0"

    def problem_key(self, params: Mapping[str, Any]) -> tuple:
        """The parameters (besides the form) that change the compiled problem's structure."""
        return (tuple(params["x_bar"]),)

    def build_problem(self, params: Mapping[str, Any], form: str):
        """Compile the design problem (cvxpy built once, with Parameters for the slider values)."""
        raise NotImplementedError

    def solve_problem(self, problem, params: Mapping[str, Any], *, form: str, solver: str) -> Design:
        """Solve the compiled ``problem`` at ``params``."""
        raise NotImplementedError

    def plant(self, params: Mapping[str, Any]):
        """The simulated plant (the plant protocol of ``ccbook.sim``)."""
        raise NotImplementedError

    def controller(self, design: Design, params: Mapping[str, Any], name: str | None = None):
        """The control law ``name`` (one of ``controllers``; default the first) built from a design."""
        raise NotImplementedError

    def disturbance(self, params: Mapping[str, Any], design: Design | None = None):
        """The disturbance of a run (default: none)."""
        return None

    def simulate(
        self, params: Mapping[str, Any], controller: str | None = None, design: Design | None = None
    ) -> tuple[Trajectory, dict]:
        """Return ``(trajectory, metrics)`` for one controller (the command line's ``simulate``)."""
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
        """Update ``artists`` in place from ``result``; returns the status detail.

        The panel writes the state (certified, not certified with the failed hypotheses, infeasible) and
        the timing itself (:func:`ccbook.views.status.status_html`); the detail is the design's figures.
        """
        raise NotImplementedError

    def bench_extra(self, settings: Sequence[Mapping[str, Any]], runs: int) -> dict[str, float]:
        """Case-specific speed figures for ``python -m ccbook bench`` (e.g. one MPC step)."""
        return {}

    def slider_params(self) -> Sequence[Param]:
        """The parameters that get a slider (or a toggle for choices)."""
        return [p for p in self.params if p.slider is not None or p.toggle]
