"""The hooks of the case protocol: the case-specific part, and the defaults a case may keep.

The entry points of :class:`ccbook.cases._base.Case` parse and check, then call these; each receives a
parsed :class:`~ccbook.cases._setting.Setting` (and a checked design). A case overrides those it needs:
``problem_key``, ``build_problem`` and ``solve_problem`` (its design problem), ``plant``, ``polytope``
and ``disturbance``, ``_controller``, ``_run`` (default: the generic engine on ``plant``, the law and
``disturbance``), ``_simulate``, ``compute`` (the Explore panel's data), ``figure_data`` (default:
``compute``'s), ``_explore_figure``, ``_explore_render`` and ``_figures`` (default: the case's ``view``
module on that data) and ``_batch_model`` (the case's ``batch`` module, a
:class:`~ccbook.loops._model.BatchModel`).
"""

from __future__ import annotations

from ccbook.cases._setting import Setting
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design
from ccbook.loops import simulate
from ccbook.sim._engine import Trajectory

__all__ = ["CaseHooks"]


class CaseHooks:
    """The hooks a case implements, with the defaults of those that have one (module notes)."""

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
