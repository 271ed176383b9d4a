"""Drawings of case ``umr-et``: the Explore view and the counterparts of Figures 42–46.

The functions draw what the case computed (``design``, ``setting``, the run ``traj``); none of them
solves or simulates. Colours as everywhere: ℰ(R) in SAFE, ℰ(P) in ATTRACTIVE, ℰ(P_c) in purple; a path
outside the workspace and wheel commands beyond their limits in WARNING.
"""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.methods.sampled._trigger import erosion_boundary
from ccbook.sim._unicycle import Lemniscate, tracking_errors
from ccbook.views import plotting
from ccbook.views._steady import nice_ceil, set_steady

__all__ = ["explore_figure", "explore_render", "figures", "switching_figure"]

_SETS = (
    ("R", plotting.SAFE, "ℰ(R)"),
    ("P", plotting.ATTRACTIVE, "ℰ(P)"),
    ("P_c", plotting.PERIODIC, "ℰ(P_c)"),
)


def _errors(traj, setting):
    ref = Lemniscate(setting["omega0"]).pose(traj.t)
    return ref, tracking_errors(traj.x, ref)


def _workspace(ax, setting):
    a, b = setting["x_max"], setting["y_max"]
    return ax.plot(
        [-a, a, a, -a, -a], [-b, -b, b, b, -b], color=plotting.CONSTRAINT, lw=1, label="workspace"
    )[0]


def _draw_sets(ax, design, lines=None) -> dict:
    lines = lines or {}
    for key, colour, label in _SETS:
        if key not in design.matrices:  # the printed point has no ℰ(P_c)
            continue
        pts = Ellipsoid(design.matrices[key]).project((1, 2)).boundary(200)
        if key in lines:
            lines[key].set_data(pts[:, 0], pts[:, 1])
        else:
            lines[key] = ax.plot(pts[:, 0], pts[:, 1], color=colour, label=label)[0]
    return lines


def _draw_threshold_set(ax, design):
    """ℰ(R) − ℰ(R_s) in e2–e3: the projected ℰ(R) eroded by the ball ℰ(R_s) (R_s = I/radius²).

    The projection of a Pontryagin difference lies inside the difference of the projections, so the
    curve bounds the projection of ℰ(R) − ℰ(R_s) from outside.
    """
    if "R_s" not in design.matrices:
        return
    X1 = np.linalg.inv(design.matrices["R"])[1:, 1:]
    radius = 1.0 / float(np.sqrt(design.matrices["R_s"][0, 0]))
    edge = erosion_boundary(np.linalg.inv(X1), radius)
    if edge.size:
        edge = np.vstack([edge, edge[:1]])
        ax.plot(edge[:, 0], edge[:, 1], "--", color=plotting.SAFE, lw=1, label="ℰ(R) − ℰ(R_s) (outer bound)")


def explore_figure(fig, setting) -> dict:
    """Path (left), e2–e3 plane with the sets (middle), errors and wheel commands (right)."""
    grid = fig.add_gridspec(2, 3, left=0.06, right=0.98, bottom=0.1, top=0.92, wspace=0.3, hspace=0.35)
    ax_path, ax_set = fig.add_subplot(grid[:, 0]), fig.add_subplot(grid[:, 1])
    ax_e, ax_u = fig.add_subplot(grid[0, 2]), fig.add_subplot(grid[1, 2])
    walls = _workspace(ax_path, setting)
    (ref_line,) = ax_path.plot([], [], "--", color="#777777", lw=1, label="reference")
    (path,) = ax_path.plot([], [], color=plotting.TRAJECTORY, lw=1.2, label="robot")
    ax_path.set_aspect("equal")
    ax_path.legend(fontsize=7, loc="lower left")
    ax_path.set_title("path", y=1.0)  # a fixed title height: no search for the room above the ticks
    ax_path.set(xlabel="x [m]", ylabel="y [m]")
    (err_path,) = ax_set.plot([], [], color=plotting.TRAJECTORY, lw=1)
    ax_set.set_xlabel("$e_2$ [m]")
    ax_set.set_ylabel("$e_3$ [m]")
    ax_set.set_title("ℰ(R), ℰ(P), ℰ(P_c) in $e_2$–$e_3$", y=1.0)
    (e1,) = ax_e.plot([], [], label="|e1| [rad]")
    (exy,) = ax_e.plot([], [], label="‖e_xy‖ [m]")
    ax_e.legend(fontsize=7)
    (v,) = ax_u.plot([], [], label="v/v_max")
    (om,) = ax_u.plot([], [], label="ω/ω_max")
    (rug,) = ax_u.plot([], [], "|", color="k", ms=6)
    ax_u.axhline(1, color=plotting.CONSTRAINT, lw=0.8)
    ax_u.axhline(-1, color=plotting.CONSTRAINT, lw=0.8)
    ax_u.legend(fontsize=7, loc="lower right")
    ax_u.set_xlabel("t [s]")
    ax_u.set_ylabel("command / limit")
    ax_e.set_ylabel("error [rad], [m]")
    ax_e.tick_params(labelbottom=False)  # the time axis is labelled once, below
    for ax in (ax_path, ax_set, ax_e, ax_u):
        ax.locator_params(nbins=5)
    return {
        "axes": (ax_path, ax_set, ax_e, ax_u),
        "ref": ref_line,
        "path": path,
        "err": err_path,
        "sets": None,
        "e": (e1, exy),
        "u": (v, om),
        "rug": rug,
        "walls": walls,
        "colours": (v.get_color(), om.get_color()),
        "drawn": {},
    }


def _rug(updates, t_final: float, bins: int = 1000) -> np.ndarray:
    """The update instants, at most one per 1/bins of the run (a rug mark is wider than that)."""
    if updates.size <= bins:
        return updates
    keep = np.unique(np.floor(updates * (bins / t_final)), return_index=True)[1]
    return updates[keep]


def explore_render(artists, result) -> str:
    """Move the artists to the new result; breaches of the workspace or wheels turn WARNING; the status.

    What did not change (the reference, the workspace, the sets of the same design) is not recomputed;
    the lines are decimated and the view limits are round numbers (:mod:`ccbook.views._steady`), so the
    panel rarely lays the figure out again.
    """
    full, p, d = result["traj"], result["setting"], result["design"]
    traj = plotting.decimate(full, 1000)
    ax_path, ax_set, ax_e, ax_u = artists["axes"]
    drawn = artists["drawn"]
    ref, e = _errors(traj, p)
    if drawn.get("ref") != (p["omega0"], p["t_final"]):
        dense = Lemniscate(p["omega0"]).pose(np.linspace(0, p["t_final"], 400))
        artists["ref"].set_data(dense[:, 0], dense[:, 1])
        drawn["ref"] = (p["omega0"], p["t_final"])
    a, b = p["x_max"], p["y_max"]
    artists["walls"].set_data([-a, a, a, -a, -a], [-b, -b, b, b, -b])
    out = np.any((np.abs(traj.x[:, 0]) > a) | (np.abs(traj.x[:, 1]) > b))
    artists["path"].set_data(traj.x[:, 0], traj.x[:, 1])
    artists["path"].set_color(plotting.WARNING if out else plotting.TRAJECTORY)
    reach = max(a, b, float(np.max(np.abs(traj.x[:, :2]))))
    set_steady(ax_path, x=reach, y=reach, margin=1.08)
    if drawn.get("sets") is not d:
        artists["sets"] = _draw_sets(ax_set, d, artists["sets"])
        drawn["sets"] = d
    artists["err"].set_data(e[:, 1], e[:, 2])
    extent = max(float(np.max(np.abs(line.get_xydata()))) for line in artists["sets"].values())
    extent = max(extent, float(np.max(np.abs(e[:, 1:]))))
    set_steady(ax_set, x=extent, y=extent)
    e_xy = np.hypot(ref[:, 0] - traj.x[:, 0], ref[:, 1] - traj.x[:, 1])
    artists["e"][0].set_data(traj.t, np.abs(e[:, 0]))
    artists["e"][1].set_data(traj.t, e_xy)
    ax_e.set_ylim(0.0, nice_ceil(1.05 * max(float(np.max(np.abs(e[:, 0]))), float(np.max(e_xy)))))
    peak = 1.0
    for k, lim in enumerate((p["v_max"], p["omega_max"])):
        ratio = traj.u[:, k] / lim
        artists["u"][k].set_data(traj.t, ratio)
        beyond = np.any(np.abs(ratio) > 1 + 1e-9)
        artists["u"][k].set_color(plotting.WARNING if beyond else artists["colours"][k])
        peak = max(peak, float(np.max(np.abs(ratio))))
    rug = _rug(full.updates, p["t_final"])
    artists["rug"].set_data(rug, np.full(rug.size, -1.1))
    top = 1.25 if peak <= 1.2 else nice_ceil(1.05 * peak)
    ax_u.set_ylim(-top, top)
    for ax in (ax_e, ax_u):
        ax.set_xlim(0.0, p["t_final"])
    gaps = np.diff(full.updates)
    gap = gaps.min() if gaps.size else float("nan")
    every = round(p["t_final"] / p["h_min"])
    return (
        f"{d.form} form: h̄ = {d.scalars['h_bar']:.3f} s, {full.updates.size} updates in "
        f"{p['t_final']:g} s (sending every h_min: {every}), min gap {gap:.4f} s"
    )


def figures(data) -> dict:
    """Figures 42–46, the updates sent against 1 kHz periodic control, and the Explore view.

    ``data``: ``design``, ``setting`` and ``traj``, the run of the switched law (120).
    """
    result, setting = data, data["setting"]
    traj, d = result["traj"], result["design"]
    ref, e = _errors(traj, setting)
    out = {}
    fig, ax = plotting.new_figure(figsize=(6, 5), layout="constrained")
    _workspace(ax, setting)
    ax.plot(ref[:, 0], ref[:, 1], "--", color="#777777", label="reference")
    ax.plot(traj.x[:, 0], traj.x[:, 1], color=plotting.TRAJECTORY, label="robot (switched (120))")
    ax.set_aspect("equal")
    ax.set(xlabel="x [m]", ylabel="y [m]")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("Figure 42: path in the workspace")
    out["fig42"] = fig
    fig = plotting.agg_figure(figsize=(7, 5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for i, (ax, name) in enumerate(zip(axes, ("x [m]", "y [m]", "θ [rad]"))):
        ax.plot(traj.t, ref[:, i], "--", color="#777777", label="reference")
        ax.plot(traj.t, traj.x[:, i], color=plotting.TRAJECTORY, label="robot")
        ax.set_ylabel(name)
    axes[-1].set_xlabel("t [s]")
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[0].set_title("Figure 43: x, y, θ against the reference")
    out["fig43"] = fig
    out["fig44"] = _commands_figure(traj, setting, d.scalars["h_bar"])
    fig, ax = plotting.new_figure(figsize=(6, 5), layout="constrained")
    _draw_sets(ax, d)
    _draw_threshold_set(ax, d)
    ax.plot(e[:, 1], e[:, 2], color=plotting.TRAJECTORY, lw=1, label="e(t)")
    ax.plot(e[0, 1], e[0, 2], "o", color=plotting.TRAJECTORY)
    ax.set_xlabel("$e_2$ [m]")
    ax.set_ylabel("$e_3$ [m]")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("Figure 45: tracking error and ellipsoids ($e_2$–$e_3$)")
    out["fig45"] = fig
    out["fig46"] = _error_norms_figure(traj, ref, e)
    out["umr_et_updates"] = _updates_figure(traj, setting)
    fig = plotting.agg_figure(figsize=(8.4, 4))
    explore_render(explore_figure(fig, setting), result)
    out["umr_et_explore"] = fig
    return out


def _error_norms_figure(traj, ref, e):
    """Figure 46: ‖(e_x, e_y)‖ and |e_θ| over time."""
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    ax.plot(traj.t, np.hypot(ref[:, 0] - traj.x[:, 0], ref[:, 1] - traj.x[:, 1]), label="‖(e_x, e_y)‖ [m]")
    ax.plot(traj.t, np.abs(e[:, 0]), label="|e_θ| [rad]")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("error norm [m], [rad]")
    ax.legend(fontsize=8)
    ax.set_title("Figure 46: tracking error norms")
    return fig


def _commands_figure(traj, setting, h_bar: float):
    """Figure 44: v and ω with their limits, and the time between updates, one dot per update.

    A rug of hundreds of update marks on a 10 s axis is a solid bar; the inter-update time
    t_{k+1} − t_k against t_k shows every update, and whether it came at h_min or later.
    """
    fig = plotting.agg_figure(figsize=(7, 5.5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True, height_ratios=(1, 1, 0.8))
    for k, (ax, name, lim) in enumerate(
        zip(axes, ("v [m/s]", "ω [rad/s]"), (setting["v_max"], setting["omega_max"]))
    ):
        plotting.plot_control(ax, traj.t, traj.u[:, k], u_max=lim, label=name)
        ax.set_xlabel("")
    gaps = np.diff(traj.updates)
    axes[2].semilogy(traj.updates[1:], gaps, ".", ms=2, color="k", label="t_{k+1} − t_k, one dot per update")
    for value, name, style in ((h_bar, "h̄", ":"), (setting["h_min"], "h_min", "--")):
        axes[2].axhline(value, color=plotting.CONSTRAINT, ls=style, lw=0.8, label=f"{name} = {value:.3g} s")
    axes[2].set(xlabel="t [s]", ylabel="time to the next update [s]")
    axes[2].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[0].set_title(f"Figure 44: wheel commands and the {traj.updates.size} updates")
    return fig


def _updates_figure(traj, setting):
    """The updates the switched law (120) sent against sending at every h_min."""
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    ax.step(traj.updates, np.arange(1, traj.updates.size + 1), where="post", label="switched (120)")
    periodic = np.floor(traj.t / setting["h_min"]) + 1
    label = f"periodic every h_min = {setting['h_min']:g} s"
    ax.plot(traj.t, periodic, "--", color=plotting.CONSTRAINT, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("updates sent")
    ax.legend(fontsize=8)
    ax.set_title("communication: updates sent")
    return fig


def switching_figure(traj, modes, title: str, t_zoom: float = 0.3):
    """The switched law (120) at work: the mode and the inter-update times, a zoom and the whole run.

    Parameters
    ----------
    traj : Trajectory
        A run of ``switched`` (signal ``mode``; ``updates``).
    modes : ndarray of int, shape (m,)
        The mode of each update (:func:`ccbook.cases.umr_et._runs.update_modes`): 0 rule (73), 1 periodic.
    title : str
    t_zoom : float
        The end of the zoom on the start [s].

    Returns
    -------
    Figure
        Top row: the mode of the last update over time; bottom row: t_{k+1} − t_k at each t_k (log
        scale), one marker per update, event-triggered and periodic in two colours.
    """
    fig = plotting.agg_figure(figsize=(8.4, 4.6), layout="constrained")
    axes = fig.subplots(2, 2, sharex="col", sharey="row")
    gaps = np.diff(traj.updates)
    ups, kinds = traj.updates[:-1], modes[:-1]
    styles = (
        (0, plotting.WARNING, "event-triggered (73), outside ℰ(P)"),
        (1, plotting.ATTRACTIVE, "periodic, inside ℰ(P)"),
    )
    for col, end in enumerate((t_zoom, traj.t[-1])):
        keep = traj.t <= end
        axes[0, col].step(traj.t[keep], traj.signals["mode"][keep], where="post", color=plotting.TRAJECTORY)
        for kind, colour, label in styles:
            sel = (kinds == kind) & (ups <= end)
            axes[1, col].plot(ups[sel], gaps[sel], ".", ms=4, color=colour, label=label)
        axes[1, col].set_xlabel("t [s]")
        axes[0, col].set_title(f"{'first' if col == 0 else 'whole run,'} {end:g} s")
    axes[0, 0].set_yticks([0, 1], ["event (73)", "periodic"])
    axes[0, 0].set_ylabel("mode of the last update")
    axes[1, 0].set_yscale("log")
    axes[1, 0].set_ylabel("time to the next update [s]")
    axes[1, 1].legend(fontsize=7, loc="lower right")
    fig.suptitle(title)
    return fig
