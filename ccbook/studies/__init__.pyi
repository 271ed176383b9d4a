"""The public names of ``ccbook.studies``, for lazy_loader and type checkers."""

from ._feasibility import certified_at, design_at, feasibility_grid, largest, smallest
from ._sweeps import SweepResult, sweep

__all__ = [
    "SweepResult",
    "certified_at",
    "design_at",
    "feasibility_grid",
    "largest",
    "smallest",
    "sweep",
]
