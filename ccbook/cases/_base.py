"""The case protocol: entry points defined once, which parse at the boundary and call the case's hooks.

Every entry point takes a raw or partial mapping of values (``case.design({"u_max": 1})``), parses
it like ``--set`` values into a :class:`~ccbook.cases._setting.Setting` (a setting of this case passes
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

:class:`Case` is these entry points over three parts, one idea each: what a case declares and the
checks against it (:mod:`ccbook.cases._declarations`: the class attributes, ``parse``,
``check_design``, ``check_form``, ...), the bounded store of compiled problems
(:mod:`ccbook.cases._store`) and the hooks with their defaults (:mod:`ccbook.cases._hook_defaults`;
``plant``, ``polytope`` and ``disturbance`` are hooks too). ``params`` names the declarations
(``Case.params``), ``setting`` a mapping of values.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ccbook.cases._declarations import CaseDeclarations
from ccbook.cases._hook_defaults import CaseHooks
from ccbook.cases._param import Param
from ccbook.cases._setting import Setting, blame_changed, blame_infeasible
from ccbook.cases._store import KEPT, ProblemStore
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._record import Design
from ccbook.lmi._solvers import check_design_solver

__all__ = ["Param", "Setting", "Case", "KEPT"]


class Case(CaseDeclarations, ProblemStore, CaseHooks):
    """The interface every thesis example implements: class attributes, entry points, hooks (module notes).

    The class attributes and checks are :class:`~ccbook.cases._declarations.CaseDeclarations`'s, the
    hooks :class:`~ccbook.cases._hook_defaults.CaseHooks`'s; ``_batch_model`` →
    :class:`ccbook.loops._model.BatchModel` (the case's plant and law kernels, the monitor of its
    certificate, boundary ``starts``, the disturbance's bounds, dt, h_min).
    """

    # The entry points: each parses, checks a design it is given, then calls the hook.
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

        A data check inside the problem that fails, or a design that does not exist, names the
        parameters the reader changed (:func:`~ccbook.cases._setting.blame_changed`,
        :func:`~ccbook.cases._setting.blame_infeasible`), not the internal data it checked.
        """
        solver = check_design_solver(solver)
        setting = self.parse(setting)
        form = self.resolve_form(setting, form)
        try:
            return self.solve_problem(self.problem(setting, form, fresh), setting, form=form, solver=solver)
        except InvalidInput as exc:
            raise blame_changed(exc, self, setting) from None
        except InfeasibleDesign as exc:
            raise blame_infeasible(exc, self, setting) from None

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
        the timing itself (:func:`ccbook.views._status.status_html`); the detail is the design's figures.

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
