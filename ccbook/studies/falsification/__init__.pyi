"""The public names of ``ccbook.studies.falsification``, for lazy_loader and type checkers."""

from ._harness import CHECK_TOLERANCE, MAX_RUNS, TOLERANCES, falsify
from ._refine import LIMIT, SHRINK

__all__ = [
    "CHECK_TOLERANCE",
    "LIMIT",
    "MAX_RUNS",
    "SHRINK",
    "TOLERANCES",
    "falsify",
]
