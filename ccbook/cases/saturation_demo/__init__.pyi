"""The public names of ``ccbook.cases.saturation_demo``, for lazy_loader and type checkers."""

from ._case import A, B, SaturationDemo

__all__ = [
    "A",
    "B",
    "SaturationDemo",
]
