"""The case protocol: entry points defined once, which parse at the boundary and call the case's hooks.

Every entry point takes a raw or partial mapping of values (``case.design({"u_max": 1})``), parses
it like ``--set`` values into a :class:`~ccbook.cases.setting.Setting` (a setting of this case passes
unchanged), checks a design it is given (a design of another case is refused), and only then calls
the case's own hook, so no case can bypass parsing:

- ``design(setting, form=None, solver=...)``, ``rebuild`` and ``problem(setting, form)`` →
  ``problem_key``, ``build_problem``, ``solve_problem`` (compiled problems are kept: :data:`KEPT`);
- ``controller(design, setting, name=None)`` → ``_controller``, a control law;
- ``run(design, setting, x0=None, *, controller=None, disturbance=None)`` → ``_run``, a ``Trajectory``
  (default: the engine on ``plant``, ``_controller`` and ``disturbance``);
- ``simulate(setting, controller=None, design=None)`` → ``_simulate``, ``(Trajectory, metrics)``;
- ``explore_compute(setting)`` → ``compute``, the data the panel draws; ``explore_figure(fig, setting)``
  and ``explore_render(artists, result)`` → ``_explore_figure``, ``_explore_render`` (the view
  module's functions on that data);
- ``figures(setting, data=None)`` → ``figure_data``, then ``_figures`` (the view's, on that data);
- ``falsify_model(setting, design)`` → ``_batch_model`` (the case's ``batch`` module).

The hooks receive a parsed setting (and a checked design); ``plant``, ``polytope`` and
``disturbance`` are hooks too. ``params`` names the declarations (``Case.params``), ``setting`` a
mapping of values.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ccbook.cases.param import Param
from ccbook.cases.setting import Setting, blame_changed, parse_setting
from ccbook.core.lru import Lru
from ccbook.errors import InvalidInput
from ccbook.lmi.record import Design
from ccbook.lmi.solvers import check_design_solver
from ccbook.loops import simulate
from ccbook.sim.engine import Trajectory

__all__ = ["Param", "Setting", "Case", "KEPT"]
KEPT = 4  #: compiled problems (or other objects built) an instance keeps; the least recently used goes first


class Case:
    """The interface every thesis example implements: class attributes, then hooks (module notes).

    ``_batch_model`` → :class:`ccbook.loops.model.BatchModel` (the case's plant and law kernels, the
    monitor of its certificate, boundary ``starts``, the disturbance's bounds, dt, h_min).
    """

    name: str = ""
    chapter: int = 0
    title: str = ""
    params: tuple[Param, ...] = ()
    forms: tuple[str, ...] = ("valid",)
    controllers: tuple[str, ...] = ()
    #: the Explore panel's feasibility map or None: ``x``, ``y`` (parameter names), ``x_values``, ``y_values``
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
    #: the parameter holding the initial state of :meth:`run`
    start: str = "x0"
    #: the case's drawing module (its folder's ``view``: ``explore_figure``, ``explore_render``, ``figures``)
    view: Any = None

    # The boundary: values are parsed once, designs checked.
    def parse(self, setting: Mapping[str, Any] | None = None) -> Setting:
        """The defaults updated with the validated values of ``setting`` (text or values).

        A :class:`Setting` this case parsed is returned unchanged (nothing is read again); any other
        mapping is read value by value, as ``--set`` values are.

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.

        Returns
        -------
        Setting

        Raises
        ------
        InvalidInput
            ``setting`` is not a mapping or is a setting of another case, a key is unknown, or a value
            is not admissible.
        """
        return parse_setting(self, setting)

    def validate(self, values: Mapping[str, Any]) -> None:
        """Checks that involve several parameters (override when needed).

        Parameters
        ----------
        values : mapping
            Every parameter's value, each admissible on its own.
        """

    def check_design(self, design: Any, required: bool = False) -> Design | None:
        """``design`` if it is a :class:`Design` of this case (None passes unless ``required``).

        Parameters
        ----------
        design : Design or None
        required : bool

        Returns
        -------
        Design or None
        """
        if design is None and not required:
            return None
        names = self.design_names or (self.name,)
        if not isinstance(design, Design):
            raise InvalidInput("design", design, f"must be a Design of case {self.name}")
        if design.name not in names:
            raise InvalidInput(
                "design",
                design.name,
                f"is a design of {design.name!r}; case {self.name} needs one of its own ({', '.join(names)})",
                hint=f"make it with get_case({self.name!r}).design(setting)",
            )
        return design

    def param(self, key: str) -> Param:
        """The parameter called ``key``; ``InvalidInput`` listing the keys otherwise.

        Parameters
        ----------
        key : str

        Returns
        -------
        Param
        """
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
        """Every parameter at its default.

        Returns
        -------
        dict
        """
        return {p.name: p.default for p in self.params}

    def check_form(self, form: str | None) -> str:
        """The form to use: the first of ``forms`` by default; ``InvalidInput`` if unknown.

        Parameters
        ----------
        form : str or None

        Returns
        -------
        str
        """
        if form is None:
            return self.forms[0]
        if form not in self.forms:
            raise InvalidInput("form", form, f"case {self.name} has forms: " + ", ".join(self.forms))
        return form

    def check_controller(self, controller: str | None) -> str:
        """The controller name to use (the first by default).

        Parameters
        ----------
        controller : str or None

        Returns
        -------
        str
        """
        if controller is None:
            return self.controllers[0]
        if controller not in self.controllers:
            raise InvalidInput(
                "controller", controller, f"case {self.name} has controllers: " + ", ".join(self.controllers)
            )
        return controller

    def resolve_form(self, setting: Mapping[str, Any], form: str | None = None) -> str:
        """An explicit ``form`` wins, then the ``form`` parameter (the Explore toggle), then the first.

        Parameters
        ----------
        setting : mapping
        form : str, optional

        Returns
        -------
        str
        """
        return self.check_form(form if form is not None else setting.get("form"))

    # Compiled problems: one bounded store per instance, keyed by the form and the structural parameters.
    def compiled(self, key: tuple, build, fresh: bool = False):
        """What ``build()`` made for ``key``, kept with the :data:`KEPT` used last (``fresh``: not kept).

        Parameters
        ----------
        key : tuple
            Hashable.
        build : callable
            ``build()`` makes the object.
        fresh : bool

        Returns
        -------
        object
        """
        return build() if fresh else self.__dict__.setdefault("_compiled", Lru(KEPT)).get(key, build)

    def problem(self, setting: Mapping[str, Any] | None = None, form: str | None = None, fresh: bool = False):
        """The compiled design problem of this form and structural setting (kept on the instance).

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.
        form : str, optional
            One of ``forms``.
        fresh : bool
            Compile anew, keep nothing.

        Returns
        -------
        object
            What :meth:`build_problem` made (a ``*Problem`` of :mod:`ccbook.methods`).
        """
        setting = self.parse(setting)
        form = self.resolve_form(setting, form)
        key = ("problem", form, *self.problem_key(setting))
        return self.compiled(key, lambda: self.build_problem(setting, form), fresh)

    # The entry points.
    def design(self, setting=None, form: str | None = None, solver: str = "CLARABEL") -> Design:
        """Solve (re-solving the compiled problem held by this instance).

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.
        form : str, optional
            One of ``forms`` (:meth:`resolve_form` when omitted).
        solver : str
            The cvxpy solver.

        Returns
        -------
        Design
            Re-checked with numpy; ``certified`` when every hypothesis holds.
        """
        return self._solve(setting, form, solver, fresh=False)

    def rebuild(self, setting=None, form: str | None = None, solver: str = "CLARABEL") -> Design:
        """Build the design problem from scratch and solve it (what re-solving avoids).

        Parameters
        ----------
        setting, form, solver
            As in :meth:`design`.

        Returns
        -------
        Design
        """
        return self._solve(setting, form, solver, fresh=True)

    def _solve(self, setting, form: str | None, solver: str, fresh: bool) -> Design:
        """:meth:`design` or :meth:`rebuild`: the checks first, then the problem and its solve.

        A data check inside the problem that fails names the parameters the reader changed
        (:func:`~ccbook.cases.setting.blame_changed`), not the internal data it checked.
        """
        solver = check_design_solver(solver)
        setting = self.parse(setting)
        form = self.resolve_form(setting, form)
        try:
            return self.solve_problem(self.problem(setting, form, fresh), setting, form=form, solver=solver)
        except InvalidInput as exc:
            raise blame_changed(exc, self, setting) from None

    def controller(self, design: Design, setting=None, name: str | None = None, **options):
        """The control law ``name`` (one of ``controllers``; default the case's) built from ``design``.

        Parameters
        ----------
        design : Design
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.
        name : str, optional
            One of ``controllers``.
        **options
            Case-specific options of the law.

        Returns
        -------
        control law
            ``law(t, x)`` gives u.
        """
        setting = self.parse(setting)
        return self._controller(self.check_design(design, True), setting, name, **options)

    def run(self, design: Design, setting=None, x0=None, *, controller=None, disturbance=None, **options):
        """One closed-loop run of the case's plant, a :class:`Trajectory`.

        Parameters
        ----------
        design : Design
        setting : mapping
            ``t_final`` and ``dt`` set the run.
        x0 : array_like, optional
            Initial state (default: the parameter named by ``start``).
        controller : str or control law, optional
            A name of ``controllers`` (default: the case's default) or a law built by
            :meth:`controller` (to read its log after the run).
        disturbance : optional
            A disturbance object (default: :meth:`disturbance`).
        **options
            Case-specific options of the run (``omr``: ``record``, the laws' signals).

        Returns
        -------
        Trajectory
        """
        setting, design = self.parse(setting), self.check_design(design, True)
        return self._run(design, setting, x0, controller=controller, disturbance=disturbance, **options)

    def simulate(self, setting=None, controller: str | None = None, design: Design | None = None):
        """``(trajectory, metrics)`` of one controller (the command line's ``simulate``).

        The controller defaults to the ``controller`` parameter (if the case has one), then the first;
        the design to ``design(setting)``.

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.
        controller : str, optional
        design : Design, optional

        Returns
        -------
        (Trajectory, dict)
            The run and its :func:`ccbook.metrics`.
        """
        setting = self.parse(setting)
        name = self.check_controller(controller if controller is not None else setting.get("controller"))
        design = self.check_design(design) or self.design(setting)
        return self._simulate(design, setting, name)

    def explore_compute(self, setting=None) -> dict:
        """Everything an Explore panel draws for ``setting``; raises a ccbook error if infeasible.

        Returns a dict with at least ``"design"`` (the :class:`Design` whose ``solve_time`` the
        status line reports) and ``"setting"`` (the parsed setting).

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.

        Returns
        -------
        dict
        """
        return self.compute(self.parse(setting))

    def explore_figure(self, fig, setting=None):
        """Draw the panel's static parts on ``fig``; returns the artists to update.

        Parameters
        ----------
        fig : matplotlib.figure.Figure
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.

        Returns
        -------
        object
        """
        return self._explore_figure(fig, self.parse(setting))

    def explore_render(self, artists, result) -> str:
        """Update ``artists`` in place from ``result`` (of :meth:`explore_compute`); the status detail.

        The panel writes the state (certified, not certified with the failed hypotheses, infeasible) and
        the timing itself (:func:`ccbook.views.status.status_html`); the detail is the design's figures.

        Parameters
        ----------
        artists : object
            What :meth:`explore_figure` returned.
        result : dict
            What :meth:`explore_compute` returned.

        Returns
        -------
        str
        """
        self.check_design(result["design"], True)
        return self._explore_render(artists, result)

    def figures(self, setting=None, data=None) -> dict:
        """Every figure of this case, name → matplotlib Figure (Agg canvas).

        ``data`` (what :meth:`figure_data` returned) draws them without solving or simulating again.

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.
        data : object, optional

        Returns
        -------
        dict
        """
        return self._figures(self.figure_data(self.parse(setting)) if data is None else data)

    def falsify_model(self, setting, design: Design):
        """The hook of :mod:`ccbook.falsification`: the certified loop as a vectorised ``BatchModel``.

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.
        design : Design

        Returns
        -------
        BatchModel
        """
        setting = self.parse(setting)
        return self._batch_model(setting, self.check_design(design, True))

    # The hooks: the case-specific part (each receives a parsed setting and a checked design).
    def problem_key(self, setting: Setting) -> tuple:
        """The values (besides the form) that change the compiled problem's structure.

        Parameters
        ----------
        setting : Setting
            Parsed by :meth:`parse`.

        Returns
        -------
        tuple
        """
        return (tuple(setting["x_bar"]),)

    def build_problem(self, setting: Setting, form: str):
        """Compile the design problem (cvxpy built once, with Parameters for the slider values).

        Parameters
        ----------
        setting : Setting
            Parsed by :meth:`parse`.
        form : str

        Returns
        -------
        object
        """
        raise NotImplementedError

    def solve_problem(self, problem, setting: Setting, *, form: str, solver: str) -> Design:
        """Solve the compiled ``problem`` at ``setting``.

        Parameters
        ----------
        problem : object
            What :meth:`build_problem` made.
        setting : Setting
            Parsed by :meth:`parse`.
        form, solver : str

        Returns
        -------
        Design
        """
        raise NotImplementedError

    def plant(self, setting: Setting):
        """The simulated plant (the plant protocol of ``ccbook.sim``).

        Parameters
        ----------
        setting : Setting
            Parsed by :meth:`parse`.

        Returns
        -------
        plant
        """
        raise NotImplementedError

    def disturbance(self, setting: Setting, design: Design | None = None):
        """The disturbance of a run (default: none).

        Parameters
        ----------
        setting : Setting
            Parsed by :meth:`parse`.
        design : Design, optional

        Returns
        -------
        disturbance or None
        """
        return None

    def _controller(self, design: Design, setting: Setting, name: str | None = None, **options):
        raise NotImplementedError

    def _run(self, design, setting, x0=None, *, controller=None, disturbance=None) -> Trajectory:
        """The generic engine on ``plant``, the law and ``disturbance``, from ``setting[start]``."""
        law = controller
        if law is None or isinstance(law, str):
            law = self._controller(design, setting, law)
        w = self.disturbance(setting, design) if disturbance is None else disturbance
        start = setting[self.start] if x0 is None else x0
        return simulate(
            self.plant(setting), law, start, t_final=setting["t_final"], dt=setting["dt"], disturbance=w
        )

    def _simulate(self, design: Design, setting: Setting, controller: str) -> tuple[Trajectory, dict]:
        raise NotImplementedError

    def compute(self, setting: Setting) -> dict:
        """The data of :meth:`explore_compute`: ``design``, ``setting`` and what the view draws.

        Parameters
        ----------
        setting : Setting
            Parsed by :meth:`parse`.

        Returns
        -------
        dict
        """
        raise NotImplementedError

    def _explore_figure(self, fig, setting: Setting):  # the static parts need the constraints only
        return self.view.explore_figure(fig, self.polytope(setting))

    def _explore_render(self, artists, result) -> str:
        return self.view.explore_render(artists, result)

    def figure_data(self, setting: Setting):
        """The designs and runs :meth:`figures` draws (default: :meth:`compute`'s).

        Parameters
        ----------
        setting : Setting
            Parsed by :meth:`parse`.

        Returns
        -------
        object
        """
        return self.compute(setting)

    def _figures(self, data) -> dict:
        return self.view.figures(data)

    def _batch_model(self, setting: Setting, design: Design):
        raise InvalidInput("case", self.name, "has no falsification hook (Case._batch_model)")

    def slider_params(self) -> Sequence[Param]:
        """The parameters that get a slider (or a toggle for choices).

        Returns
        -------
        list of Param
        """
        return [p for p in self.params if p.slider is not None or p.toggle]
