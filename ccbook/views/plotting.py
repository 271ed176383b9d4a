"""Drawing sets, trajectories and control signals on a given matplotlib axes.

Every ``plot_*`` takes ``ax`` first and returns its artists. Functions that draw data which a
slider changes accept ``artists=`` (what an earlier call returned) and then update those artists in
place with ``set_data`` instead of drawing new ones; the caller then redraws (the Explore panel blits:
:mod:`ccbook.views._blit`).
Parts of a trajectory that break a state constraint, and parts of a control signal outside the
saturation band, are drawn again on top in :data:`WARNING`. Nothing here calls ``plt.show()`` or
writes ``rcParams``; :func:`book_style` is a context manager.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import replace

import matplotlib as mpl
import numpy as np
from matplotlib.patches import Polygon

from ccbook.errors import InvalidInput

__all__ = [
    "WARNING",
    "SAFE",
    "ATTRACTIVE",
    "CONSTRAINT",
    "book_style",
    "plot_ellipsoid",
    "plot_ellipsoid3d",
    "plot_polytope",
    "plot_state",
    "plot_phase",
    "plot_control",
    "plot_barrier",
    "envelope",
    "decimate",
    "new_figure",
    "agg_figure",
]

WARNING = "#d62728"
SAFE = "#1f77b4"
ATTRACTIVE = "#2ca02c"
CONSTRAINT = "#555555"
TRAJECTORY = "#444444"
PERIODIC = "#9467bd"  # ℰ(P_c), the set of the periodic law (chapters 5 and 8)

_STYLE = {"figure.figsize": (6.4, 4.0), "figure.dpi": 100, "axes.grid": True, "grid.alpha": 0.3}
_STYLE |= {"axes.spines.top": False, "axes.spines.right": False, "lines.linewidth": 1.5}
_STYLE |= {"legend.frameon": False, "font.size": 10}


@contextmanager
def book_style():
    """The workbook's plot style, applied only inside the ``with`` block."""
    with mpl.rc_context(_STYLE):
        yield


def agg_figure(**kwargs):
    """An empty figure with its own Agg canvas, made without pyplot (no global figure list)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def new_figure(nrows: int = 1, ncols: int = 1, **kwargs):
    """An Agg figure (see :func:`agg_figure`) and its axes."""
    fig = agg_figure(**kwargs)
    return fig, fig.subplots(nrows, ncols, squeeze=True)


def envelope(t, y, max_points: int = 1000):
    """Bin a signal for drawing: bin times, minimum, maximum and mean, at most ``max_points`` bins.

    A chattering signal (the discontinuous ISM switches every step) cannot be simplified by the
    renderer: 10 000 zig-zags cost more than the rest of the figure. Drawn as the band
    [minimum, maximum] with the bin mean on top it looks the same, and the mean of a chattering
    u_I is its equivalent control. For a smooth signal the band is invisible and the mean is the
    signal.

    Returns
    -------
    t, lo, hi, mean : ndarray, shape (M,)
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    k = max(1, int(np.ceil(y.size / max_points)))
    m = (y.size // k) * k
    if m == 0:
        return t, y, y, y
    yb = y[:m].reshape(-1, k)
    return t[:m].reshape(-1, k)[:, 0], yb.min(axis=1), yb.max(axis=1), yb.mean(axis=1)


def decimate(x, max_points: int = 2000):
    """Every k-th row (and the last) of an array or of every signal of a run: at most ``max_points`` + 1.

    For drawing only: the checks use the full run.
    """
    k = max(1, int(np.ceil(len(x.t if hasattr(x, "t") else x) / max_points)))
    if k == 1 or not hasattr(x, "t"):
        return x if k == 1 else np.concatenate([x[::k], x[-1:]])
    cut = {name: decimate(getattr(x, name), max_points) for name in ("t", "x", "u", "w")}
    return replace(x, signals={s: decimate(v, max_points) for s, v in x.signals.items()}, **cut)


def _breach_runs(bad: np.ndarray, *signals: np.ndarray) -> list[np.ndarray]:
    """Only the samples of each breach run (with a neighbour on each side), NaN between runs.

    Keeps the warning overlay exact (every broken sample is drawn) and short (the rest is not).
    """
    show = bad.copy()
    show[1:] |= bad[:-1]
    show[:-1] |= bad[1:]
    idx = np.flatnonzero(show)
    if idx.size == 0:
        return [np.array([np.nan]) for _ in signals]
    gaps = np.flatnonzero(np.diff(idx) > 1) + 1
    out = []
    for sig in signals:
        parts = np.split(sig[idx], gaps)
        out.append(np.concatenate([np.append(p, np.nan) for p in parts]))
    return out


def _ellipse_xy(ellipsoid, coords) -> np.ndarray:
    ell = ellipsoid if ellipsoid.n == 2 and tuple(coords) == (0, 1) else ellipsoid.project(coords)
    return ell.boundary()


def plot_ellipsoid(ax, ellipsoid, coords=(0, 1), *, artists=None, **style):
    """Draw the boundary of ℰ (projected onto ``coords`` when n > 2); returns the Line2D."""
    xy = _ellipse_xy(ellipsoid, coords)
    if artists is not None:
        artists.set_data(xy[:, 0], xy[:, 1])
        return artists
    style.setdefault("color", SAFE)
    (line,) = ax.plot(xy[:, 0], xy[:, 1], **style)
    return line


def plot_ellipsoid3d(ax, ellipsoid, num: int = 30, **style):
    """Draw a translucent surface of a 3-D ellipsoid on a 3-D axes; returns the surface."""
    X, Y, Z = ellipsoid.surface(num)
    style.setdefault("color", SAFE)
    style.setdefault("alpha", 0.15)
    return ax.plot_surface(X, Y, Z, linewidth=0, **style)


def plot_polytope(ax, polytope, coords=(0, 1), **style):
    """Draw a bounded polytope (projected onto ``coords`` when n > 2) as an outlined patch."""
    poly = polytope if polytope.n == 2 and tuple(coords) == (0, 1) else polytope.project(coords)
    if poly.n != 2:
        raise InvalidInput("coords", coords, "must select two coordinates")
    style.setdefault("edgecolor", CONSTRAINT)
    style.setdefault("facecolor", "none")
    style.setdefault("linestyle", "--")
    patch = Polygon(poly.vertices(), closed=True, **style)
    ax.add_patch(patch)
    ax.update_datalim(poly.vertices())
    ax.autoscale_view()
    return patch


def _face_bounds(polytope, i: int) -> list[float]:
    """Values of x_i at the faces that involve coordinate i alone."""
    b = polytope.b
    alone = (b[:, i] != 0) & (np.count_nonzero(b, axis=1) == 1)
    return sorted(1.0 / b[alone, i])


def _breaches(polytope, x: np.ndarray, coords) -> np.ndarray:
    """Samples at which a face involving any of ``coords`` is broken."""
    involved = np.any(polytope.b[:, list(coords)] != 0, axis=1)
    return np.any(x @ polytope.b[involved].T > 1.0 + 1e-12, axis=1)


def plot_state(ax, traj, i: int, *, polytope=None, artists=None, **style):
    """x_i(t) with the constraint lines of the faces on x_i; breaches in :data:`WARNING`.

    Returns a dict of artists (``line``, ``breach``, ``bounds``) that ``artists=`` accepts.
    """
    x = traj.x[:, i]
    bad = np.zeros(x.size, bool) if polytope is None else _breaches(polytope, traj.x, [i])
    t_bad, x_bad = _breach_runs(bad, traj.t, x)
    if artists is not None:
        artists["line"].set_data(decimate(traj.t), decimate(x))
        artists["breach"].set_data(t_bad, x_bad)
        return artists
    style.setdefault("color", TRAJECTORY)
    (line,) = ax.plot(decimate(traj.t), decimate(x), **style)
    label = "constraint broken" if np.any(bad) else "_nolegend_"
    (breach,) = ax.plot(t_bad, x_bad, color=WARNING, lw=2.5, label=label)
    bounds = []
    if polytope is not None:
        bounds = [ax.axhline(v, color=CONSTRAINT, ls="--", lw=1) for v in _face_bounds(polytope, i)]
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"$x_{i + 1}$")
    return {"line": line, "breach": breach, "bounds": bounds}


def plot_phase(ax, traj, coords=(0, 1), *, polytope=None, artists=None, **style):
    """The path of (x_i, x_j); samples outside the polytope in :data:`WARNING`.

    Returns a dict of artists (``line``, ``breach``, ``start``) that ``artists=`` accepts.
    """
    i, j = coords
    xi, xj = traj.x[:, i], traj.x[:, j]
    bad = np.zeros(xi.size, bool) if polytope is None else _breaches(polytope, traj.x, range(traj.x.shape[1]))
    bi, bj = _breach_runs(bad, xi, xj)
    if artists is not None:
        artists["line"].set_data(decimate(xi), decimate(xj))
        artists["breach"].set_data(bi, bj)
        artists["start"].set_data([xi[0]], [xj[0]])
        return artists
    style.setdefault("color", TRAJECTORY)
    (line,) = ax.plot(decimate(xi), decimate(xj), **style)
    (breach,) = ax.plot(bi, bj, color=WARNING, lw=2.5)
    (start,) = ax.plot([xi[0]], [xj[0]], "o", color=style["color"], ms=4)
    ax.set_xlabel(f"$x_{i + 1}$")
    ax.set_ylabel(f"$x_{j + 1}$")
    return {"line": line, "breach": breach, "start": start}


def plot_control(ax, t, u, *, u_max=None, artists=None, label: str = "u", **style):
    """A control signal u(t) with the saturation band ±u_max; excursions in :data:`WARNING`.

    The signal is drawn by :func:`envelope`: its binned mean as a line and its min–max band shaded
    (a collection, which ``relim`` ignores: set the y-limits when the band matters), so chattering
    stays visible and cheap to draw.

    Parameters
    ----------
    t : ndarray, shape (N,)
    u : ndarray, shape (N,)
        One input channel.
    u_max : float, optional
    """
    tb, lo, hi, mean = envelope(t, u)
    limit = np.inf if u_max is None else u_max * (1 + 1e-9)
    over = np.where(hi > limit, hi, np.where(lo < -limit, lo, np.nan))
    verts = np.concatenate([np.column_stack([tb, lo]), np.column_stack([tb[::-1], hi[::-1]])])
    if artists is not None:
        artists["line"].set_data(tb, mean)
        artists["spread"].set_verts([verts])
        artists["breach"].set_data(tb, over)
        for line, sign in zip(artists["band"], (1, -1)):
            line.set_ydata([sign * u_max] * 2)
        return artists
    style.setdefault("color", SAFE)
    (line,) = ax.plot(tb, mean, label=label, **style)
    spread = ax.fill_between(tb, lo, hi, color=line.get_color(), alpha=0.25, lw=0)
    (breach,) = ax.plot(tb, over, color=WARNING, lw=2.5)
    band = []
    if u_max is not None:
        band = [ax.axhline(s * u_max, color=CONSTRAINT, ls="--", lw=1) for s in (1, -1)]
    ax.set_xlabel("t [s]")
    ax.set_ylabel(label)
    return {"line": line, "spread": spread, "breach": breach, "band": band}


def plot_barrier(ax_map, ax_cut, ellipsoid, *, levels: int = 21):
    """The barrier Lyapunov function V(x) = ln(1/(1 − xᵀRx)) of section 2.3 over a 2-D ℰ(R).

    ``ax_map`` gets filled contours of V inside ℰ(R) (with a colourbar and axis labels) and its boundary
    (where V → ∞) in :data:`WARNING`; ``ax_cut`` gets V along the line through the centre and the
    boundary point of the first axis direction, x = s·x_b with −1 < s < 1, where V = ln(1/(1 − s²)).
    Returns the contour set.
    """
    edge = ellipsoid.boundary(400)
    reach = np.max(np.abs(edge - ellipsoid.center), axis=0)
    g = np.linspace(-1.0, 1.0, 201)
    X, Y = np.meshgrid(ellipsoid.center[0] + g * reach[0], ellipsoid.center[1] + g * reach[1])
    level = ellipsoid.level(np.column_stack([X.ravel(), Y.ravel()])).reshape(X.shape)
    V = np.where(level < 1.0, -np.log(np.clip(1.0 - level, 1e-12, None)), np.nan)
    cs = ax_map.contourf(X, Y, V, levels=np.linspace(0, 5, levels), extend="max")
    ax_map.figure.colorbar(cs, ax=ax_map, label="V(x)", shrink=0.9)
    ax_map.plot(edge[:, 0], edge[:, 1], color=WARNING, label="boundary: V → ∞")
    ax_map.set(title="V(x) = ln(1/(1 − xᵀRx)) on ℰ(R)", xlabel="$x_1$", ylabel="$x_2$")
    ax_map.legend(loc="upper right")
    point = edge[0] - ellipsoid.center
    s = np.linspace(-0.999, 0.999, 400)
    ax_cut.plot(s, -np.log(1.0 - s**2), color=SAFE)
    for side in (-1, 1):
        ax_cut.axvline(side, color=WARNING, ls="--")
    ax_cut.set(xlabel=f"s, along x = s·({point[0]:.2f}, {point[1]:.2f})", ylabel="V")
    ax_cut.set_title("a barrier: V → ∞ at the boundary")
    return cs
