"""The public names of ``ccbook.thesis``, for lazy_loader and type checkers."""

from . import ch3, ch4, ch5, ch6, ch7, ch8
from ._lemma6 import corrected_printed_lmis
from .ch5 import lemma7_reading_eig, printed_79_margin
from .ch8 import CH8

__all__ = [
    "CH8",
    "ch3",
    "ch4",
    "ch5",
    "ch6",
    "ch7",
    "ch8",
    "corrected_printed_lmis",
    "lemma7_reading_eig",
    "printed_79_margin",
]
