"""The public names of ``ccbook.cases``, for lazy_loader and type checkers."""

from ._base import Case
from ._param import Param
from ._registry import CASES, case_names, cases_of_chapter, explore_case, get_case

__all__ = [
    "CASES",
    "Case",
    "Param",
    "case_names",
    "cases_of_chapter",
    "explore_case",
    "get_case",
]
