"""What the package ``ccbook.cases`` defines itself.

``CASES``, ``case_names``, ``get_case``, ``cases_of_chapter``, ``explore_case``.
"""

from __future__ import annotations

from ccbook.cases._base import Case
from ccbook.cases.et_example._case import EtExample
from ccbook.cases.ip_example._case import IpExample
from ccbook.cases.omr._case import OmrCase
from ccbook.cases.pendulum._case import PendulumCase
from ccbook.cases.saturation_demo._case import SaturationDemo
from ccbook.cases.umr._case import UmrLemniscate, UmrSine
from ccbook.cases.umr_et._case import UmrEt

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
        The panel (:class:`ccbook.views._panel.ExplorePanel`; it displays itself in a notebook).
    """
    from ccbook.views._panel import explore

    return explore(get_case(case) if isinstance(case, str) else case, **overrides)
