"""The public names of ``ccbook.cli``, for lazy_loader and type checkers."""

from ._io import EXIT_CODES, emit, fail
from ._main import main

__all__ = [
    "EXIT_CODES",
    "emit",
    "fail",
    "main",
]
