"""The public names of ``ccbook.cases.custom``, for lazy_loader and type checkers."""

from ._matrices import METHODS, from_matrices

__all__ = [
    "METHODS",
    "from_matrices",
]
