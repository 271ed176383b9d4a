"""The public names of ``ccbook.cases.omr``, for lazy_loader and type checkers."""

from ._case import OmrCase
from ._printed import decay_bound, printed_rows

__all__ = [
    "OmrCase",
    "decay_bound",
    "printed_rows",
]
