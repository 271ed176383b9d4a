"""The feasibility map of a sweep: certified, solved but not certified, infeasible, per grid cell."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Patch

from ccbook.views._feasibility import CERTIFIED, FILL, INFEASIBLE, NOT_CERTIFIED

__all__ = ["plot_feasibility_map"]

#: the three states of a cell, their codes and the fill colours of the Explore panel's map
_STATES = (
    ("infeasible", INFEASIBLE, FILL[INFEASIBLE]),
    ("solved, not certified", NOT_CERTIFIED, FILL[NOT_CERTIFIED]),
    ("certified", CERTIFIED, FILL[CERTIFIED]),
)


def plot_feasibility_map(ax, result, *, legend: bool = True):
    """Draw a :class:`ccbook.studies._sweeps.SweepResult` as a map of the three certificate states.

    Parameters
    ----------
    ax : matplotlib Axes
    result : ccbook.studies._sweeps.SweepResult
        Its grid has shape (ny, nx): rows are the y parameter, columns the x parameter.
    legend : bool
        Add a legend naming the three states.

    Returns
    -------
    matplotlib.image.AxesImage
    """
    code = np.where(result.certified, CERTIFIED, np.where(result.feasible, NOT_CERTIFIED, INFEASIBLE))
    cmap = ListedColormap([colour for _, _, colour in _STATES])
    norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5], cmap.N)
    xs, ys = np.asarray(result.xs, float), np.asarray(result.ys, float)
    image = ax.imshow(
        code,
        origin="lower",
        aspect="auto",
        cmap=cmap,
        norm=norm,
        extent=_extent(xs) + _extent(ys),
        interpolation="nearest",
    )
    ax.set_xlabel(result.x_key)
    ax.set_ylabel(result.y_key)
    ax.set_title(f"{result.case}: where designs exist")
    if legend:
        handles = [Patch(color=colour, label=label) for label, _, colour in _STATES]
        ax.legend(handles=handles, loc="upper left", fontsize="small", framealpha=0.9)
    return image


def _extent(values: np.ndarray) -> list[float]:
    if values.size == 1:
        return [values[0] - 0.5, values[0] + 0.5]
    step = (values[-1] - values[0]) / (values.size - 1)
    return [values[0] - step / 2, values[-1] + step / 2]
