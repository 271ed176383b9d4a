"""The public names of ``ccbook.cases.umr_et``, for lazy_loader and type checkers."""

from ._case import UmrEt
from ._runs import Slips, tracking_table, update_modes
from ._view import switching_figure

__all__ = [
    "Slips",
    "UmrEt",
    "switching_figure",
    "tracking_table",
    "update_modes",
]
