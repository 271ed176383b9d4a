"""Named, documented parameter sets for the thesis's examples.

A case bundles one example: its parameters (with defaults, meaning and admissible range), its
design, its closed-loop simulations, its figures and the compute/render pair behind its Explore
panel. Notebooks, the command line, the benchmark and the tests all use the same case objects.

``get_case(name)`` returns a fresh instance; a case keeps its compiled design problem on the
instance, so re-solving with new slider values does not rebuild it, and two instances share nothing.
"""

from __future__ import annotations

from .base import Case, Param
from .et_example import EtExample
from .ip_example import IpExample
from .pendulum import PendulumCase
from .saturation_demo import SaturationDemo

__all__ = ["Case", "Param", "CASES", "get_case", "case_names", "cases_of_chapter"]

CASES: dict[str, type[Case]] = {cls.name: cls for cls in (SaturationDemo, PendulumCase, IpExample, EtExample)}


def case_names() -> list[str]:
    """The registered case names, in chapter order."""
    return sorted(CASES, key=lambda name: (CASES[name].chapter, name))


def get_case(name: str) -> Case:
    """A fresh instance of the case ``name``.

    Raises
    ------
    InvalidInput
        For an unknown name (the message lists the known ones).
    """
    from ..errors import InvalidInput

    if name not in CASES:
        raise InvalidInput("case", name, "unknown case", hint="known cases: " + ", ".join(case_names()))
    return CASES[name]()


def cases_of_chapter(chapter: int) -> list[str]:
    """Names of the cases that belong to a thesis chapter."""
    return [name for name in case_names() if CASES[name].chapter == chapter]
