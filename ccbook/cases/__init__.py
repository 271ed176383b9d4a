"""Named, documented parameter sets for the thesis's examples.

A case bundles one example: its parameters (with defaults, meaning and admissible range), its
design, its closed-loop simulations, its figures and the compute/render pair behind its Explore
panel. Notebooks, the command line, the benchmark and the tests all use the same case objects.

A case is a folder, ``cases/<name>/``: ``case.py`` (the case class: parameters, design, runs),
``view.py`` (its figures and Explore drawing), ``batch.py`` (its falsification hook) and, where they
fit, modules of one idea each (``omr/printed.py``: the thesis's printed designs judged by the LMIs).
``base`` holds the protocol's entry points (parse once, check the design, call the hook) over three
parts: ``declarations`` (a case's class attributes and the checks against them), ``store`` (the
compiled problems an instance keeps) and ``hook_defaults`` (the hooks and their defaults); ``param``
is the parameter declaration, ``setting`` the parsed values, ``hooks`` what the falsification hooks
share.

``from_matrices(method, A=..., B=..., ...)`` (:mod:`ccbook.cases.custom`) makes a chapter 2, 3 or 5
case of a plant of your own (not registered: the command line knows the thesis's cases only).

``get_case(name)`` returns a fresh instance; a case keeps its compiled design problems on the
instance (the few used last, :data:`ccbook.cases.base.KEPT`), so re-solving with new slider values does
not rebuild them, and two instances share nothing.
"""

from __future__ import annotations

from ccbook.cases.base import Case, Param
from ccbook.cases.et_example.case import EtExample
from ccbook.cases.ip_example.case import IpExample
from ccbook.cases.omr.case import OmrCase
from ccbook.cases.pendulum.case import PendulumCase
from ccbook.cases.saturation_demo.case import SaturationDemo
from ccbook.cases.umr.case import UmrLemniscate, UmrSine
from ccbook.cases.umr_et.case import UmrEt

__all__ = ["Case", "Param", "CASES", "get_case", "case_names", "cases_of_chapter", "explore_case"]

CASES: dict[str, type[Case]] = {
    cls.name: cls
    for cls in (SaturationDemo, PendulumCase, IpExample, EtExample, OmrCase, UmrLemniscate, UmrSine, UmrEt)
}


def case_names() -> list[str]:
    """The registered case names, in chapter order.

    Returns
    -------
    list of str
        The names ``get_case`` accepts, ordered by chapter, then name.
    """
    return sorted(CASES, key=lambda name: (CASES[name].chapter, name))


def get_case(name: str) -> Case:
    """A fresh instance of the case ``name``.

    Parameters
    ----------
    name : str
        One of :func:`case_names`.

    Returns
    -------
    Case

    Raises
    ------
    InvalidInput
        For an unknown name (the message lists the known ones).

    Examples
    --------
    >>> from ccbook import get_case
    >>> case = get_case("saturation-demo")
    >>> setting = case.parse({"u_max": 1.0})
    >>> design = case.design(setting)
    >>> design.certified, case.run(design, setting).x.shape[1]
    (True, 2)
    """
    from ccbook.errors import InvalidInput

    if not isinstance(name, str) or name not in CASES:
        raise InvalidInput("case", name, "unknown case", hint="known cases: " + ", ".join(case_names()))
    return CASES[name]()


def cases_of_chapter(chapter: int) -> list[str]:
    """Names of the cases that belong to a thesis chapter."""
    return [name for name in case_names() if CASES[name].chapter == chapter]


def explore_case(case: Case | str, **overrides):
    """The Explore panel of a case, e.g. ``explore_case("saturation-demo", u_max=0.8)``.

    ``case`` is a case name or a :class:`Case` instance (whose compiled problem the panel re-solves);
    ``overrides`` set the starting value of any parameter. Needs ipywidgets.

    Parameters
    ----------
    case : str or Case
        The case.
    **overrides
        Starting values, by parameter name.

    Returns
    -------
    ExplorePanel
        The panel (:class:`ccbook.views.panel.ExplorePanel`; it displays itself in a notebook).
    """
    from ccbook.views.panel import explore

    return explore(get_case(case) if isinstance(case, str) else case, **overrides)
