"""The public names of ``ccbook.cases.umr``, for lazy_loader and type checkers."""

from ._case import UmrCase, UmrLemniscate, UmrSine, run_table
from ._slips import ExtremeSlip

__all__ = [
    "ExtremeSlip",
    "UmrCase",
    "UmrLemniscate",
    "UmrSine",
    "run_table",
]
