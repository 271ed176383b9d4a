"""Drawing interval predictions: tubes [x̲(t), x̄(t)] and the shading of the MPC's samples.

Same conventions as :mod:`ccbook.views.plotting`: ``ax`` first, artists returned, ``artists=`` updates in
place (the tube is one polygon whose vertices are replaced).
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Polygon

from ccbook.views import plotting

__all__ = ["plot_tube", "shade_mpc", "tube", "MPC_COLOUR"]

MPC_COLOUR = "#ff7f0e"


def tube(traj, i: int) -> tuple[np.ndarray, np.ndarray]:
    """The reported interval of state i along a run of the IP-based controller: (x̲_i(t), x̄_i(t))."""
    return traj.signals[f"x_lo{i + 1}"], traj.signals[f"x_hi{i + 1}"]


def _tube_xy(t, lo, hi) -> np.ndarray:
    return np.column_stack([np.concatenate([t, t[::-1]]), np.concatenate([lo, hi[::-1]])])


def plot_tube(ax, t, lo, *, hi, artists=None, **style):
    """The band lo(t) ≤ · ≤ hi(t) as one polygon; returns it (``artists=`` replaces its vertices)."""
    xy = _tube_xy(np.asarray(t), np.asarray(lo), np.asarray(hi))
    if artists is not None:
        artists.set_xy(xy)
        return artists
    style.setdefault("facecolor", plotting.SAFE)
    style.setdefault("alpha", 0.25)
    style.setdefault("edgecolor", "none")
    patch = Polygon(xy, closed=True, **style)
    ax.add_patch(patch)
    ax.update_datalim(xy)
    ax.autoscale_view()
    return patch


def shade_mpc(ax, log, h: float, *, artists=None):
    """Shade the sampling intervals on which the MPC chose the input; returns the collection."""
    if artists is not None:
        artists.remove()
    t = np.asarray(log["t"])
    on = np.asarray(log["mode"]) == 0
    edges = np.append(t, t[-1] + h) if t.size else t
    return ax.fill_between(
        np.repeat(edges, 2)[1:-1],
        0,
        1,
        where=np.repeat(on, 2),
        transform=ax.get_xaxis_transform(),
        color=MPC_COLOUR,
        alpha=0.15,
        lw=0,
        label="MPC active",
    )
