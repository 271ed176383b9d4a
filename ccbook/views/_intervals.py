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
    """The reported interval of state i along a run of the IP-based controller: (x̲_i(t), x̄_i(t)).

    Parameters
    ----------
    traj : Trajectory
        A run whose signals hold ``x_lo<i+1>`` and ``x_hi<i+1>``.
    i : int
        The state's index (0-based).

    Returns
    -------
    (ndarray, ndarray)
        x̲_i(t) and x̄_i(t), shape (T,) each.
    """
    return traj.signals[f"x_lo{i + 1}"], traj.signals[f"x_hi{i + 1}"]


def _tube_xy(t, lo, hi) -> np.ndarray:
    return np.column_stack([np.concatenate([t, t[::-1]]), np.concatenate([lo, hi[::-1]])])


def plot_tube(ax, t, lo, *, hi, artists=None, **style):
    """The band lo(t) ≤ · ≤ hi(t) as one polygon; returns it (``artists=`` replaces its vertices).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    t, lo, hi : array_like, shape (T,)
        The times and the band's lower and upper edges.
    artists : matplotlib.patches.Polygon, optional
        The polygon of an earlier call: its vertices are replaced (no new artist).
    **style
        Polygon properties (defaults: the safe-set colour, alpha 0.25, no edge).

    Returns
    -------
    matplotlib.patches.Polygon
    """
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
    """Shade the sampling intervals on which the MPC chose the input; returns the collection.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    log : mapping
        The controller's log: ``t`` (the sampling instants) and ``mode`` (0 where the MPC chose u).
    h : float
        The sampling period [s].
    artists : matplotlib.collections.PolyCollection, optional
        The shading of an earlier call, removed first.

    Returns
    -------
    matplotlib.collections.PolyCollection
    """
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
