"""The public names of ``ccbook.cases.et_example``, for lazy_loader and type checkers."""

from ._case import EtExample

__all__ = [
    "EtExample",
]
