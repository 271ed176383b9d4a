"""The public names of ``ccbook.methods``, for lazy_loader and type checkers."""

from ._saturation import SaturationDesign, SaturationProblem

__all__ = [
    "SaturationDesign",
    "SaturationProblem",
]
