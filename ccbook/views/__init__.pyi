"""The public names of ``ccbook.views``, for lazy_loader and type checkers."""

from . import plotting
from ._animation import robot_animation
from ._intervals import plot_tube, shade_mpc, tube
from ._sweep import plot_feasibility_map
from ._tables import markdown_table

__all__ = [
    "markdown_table",
    "plot_feasibility_map",
    "plot_tube",
    "plotting",
    "robot_animation",
    "shade_mpc",
    "tube",
]
