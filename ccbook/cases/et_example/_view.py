"""Drawings of case ``et-example``: the Explore view and the counterparts of Figures 20–22.

The functions draw what the case computed (``design``, ``setting``, the ``chain`` of designs, the runs,
the box ``box``); none of them solves or simulates. Colours: ℰ(R) in SAFE, ℰ(P) in ATTRACTIVE, ℰ(P_c)
in purple, the threshold set ℰ(R) − ℰ(R_s) dashed; parts of a path outside the state box and of u
outside ±u_max in WARNING (as everywhere).
"""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.views import plotting
from ccbook.views._status import fixed, number
from ccbook.views._steady import set_steady_data

__all__ = ["explore_figure", "explore_render", "figures"]


def _sets(ax) -> dict:
    return {
        "R": ax.plot([], [], color=plotting.SAFE, label="ℰ(R)")[0],
        "P": ax.plot([], [], color=plotting.ATTRACTIVE, label="ℰ(P)")[0],
        "P_c": ax.plot([], [], color=plotting.PERIODIC, label="ℰ(P_c)")[0],
        "edge": ax.plot([], [], color=plotting.SAFE, ls=":", label="ℰ(R) − ℰ(R_s)")[0],
    }


def _draw_sets(lines: dict, result) -> None:
    d = result["design"]
    for key in ("R", "P", "P_c"):
        plotting.plot_ellipsoid(None, Ellipsoid(d.matrices[key]), artists=lines[key])
    edge = result["chain"]["edge"]
    closed = np.vstack([edge, edge[:1]]) if len(edge) else np.empty((0, 2))
    lines["edge"].set_data(closed[:, 0], closed[:, 1])


def explore_figure(fig, box) -> dict:
    """Phase portrait on the left, x(t) and u(t) with the update instants on the right."""
    grid = fig.add_gridspec(2, 2, width_ratios=[1.0, 1.3])
    ax_phase = fig.add_subplot(grid[:, 0])
    ax_x = fig.add_subplot(grid[0, 1])
    ax_u = fig.add_subplot(grid[1, 1], sharex=ax_x)
    plotting.plot_polytope(ax_phase, box, label="state box")
    sets = _sets(ax_phase)
    ax_phase.legend(loc="lower left", fontsize=7)
    ax_phase.set_xlabel("$x_1$")
    ax_phase.set_ylabel("$x_2$")
    ax_x.set_ylabel("$x_1$, $x_2$")
    ax_u.set_xlabel("t [s]")
    ax_u.set_ylabel("u")
    ax_x.tick_params(labelbottom=False)
    (rug,) = ax_u.plot([], [], "|", color="k", ms=8, label="updates")
    ax_phase.set_title("sets and the switched run from x(0)", fontsize=9)
    for ax in (ax_phase, ax_x, ax_u):
        ax.locator_params(nbins=5)  # text is most of a redraw: fewer tick labels, a faster panel
    return {
        "axes": (ax_phase, ax_x, ax_u),
        "sets": sets,
        "path": None,
        "x": [None, None],
        "u": None,
        "rug": rug,
    }


def explore_render(artists, result) -> str:
    """Move every artist to the new result (first call creates the path and signal lines); the status.

    The status gives h̄ and the updates sent, the gains and Lemma 8's margins.
    """
    ax_phase, ax_x, ax_u = artists["axes"]
    full, setting, box = result["traj"], result["setting"], result["box"]
    traj = plotting.decimate(full)
    _draw_sets(artists["sets"], result)
    artists["path"] = plotting.plot_phase(ax_phase, traj, polytope=box, artists=artists["path"], lw=1.0)
    for i in range(2):
        artists["x"][i] = plotting.plot_state(
            ax_x, traj, i, polytope=box, artists=artists["x"][i], color=("#444444", "#8c564b")[i]
        )
    ax_x.set_xlabel("")
    ax_x.set_ylabel("$x_1$, $x_2$")
    u_max = setting["u_max"]
    artists["u"] = plotting.plot_control(ax_u, traj.t, traj.u[:, 0], u_max=u_max, artists=artists["u"])
    artists["rug"].set_data(full.updates, np.full(full.updates.size, -1.1 * u_max))
    # round view limits (views.steady): a slider step rarely moves them, so the panel blits
    set_steady_data(ax_phase)
    for ax in (ax_x, ax_u):
        set_steady_data(ax, x=False)
        ax.autoscale_view()  # the time axis
    return _status(result)


def _status(result) -> str:
    d, traj, p = result["design"], result["traj"], result["setting"]
    gaps = np.diff(traj.updates)
    gap = gaps.min() if gaps.size else float("nan")
    K, K2 = d.matrices["K"][0], d.matrices["K2"][0]
    l8 = result["chain"]["lemma8"].checks
    return (
        f"{d.form} form: h̄ = {d.scalars['h_bar']:.3f} s ({d.scalars['lemma9_tests']:.0f} solves), "
        f"{traj.updates.size} updates in {p['t_final']:g} s (periodic at h_min: "
        f"{round(p['t_final'] / p['h_min'])}), min gap {gap:.3f} s, "
        f"K = {fixed(K)}, K2 = {fixed(K2)}; "
        f"Lemma 8 (κ1, γ2): (72) margin t = {number(l8['(72)'].value, 3)} (> 0 needed), "
        f"(77) γ2 w_max²/(2κ1) = {number(l8['(77)'].value, 3)} (≤ 1 needed)"
    )


def _mode_spans(ax, traj) -> None:
    mode = traj.signals.get("mode")
    if mode is None or not np.any(mode > 0.5):
        return
    inside = np.append(mode > 0.5, False).astype(int)
    starts = np.flatnonzero(np.diff(np.concatenate([[0], inside])) == 1)
    ends = np.flatnonzero(np.diff(np.concatenate([[0], inside])) == -1)
    for k, (a, b) in enumerate(zip(starts, ends)):
        ax.axvspan(
            traj.t[a],
            traj.t[min(b, traj.t.size - 1)],
            color=plotting.ATTRACTIVE,
            alpha=0.08,
            label="periodic law (inside ℰ(P))" if k == 0 else None,
        )


def figures(data) -> dict:
    """Figures 20 (states), 21 (control), 22 (phase portrait), the updates, and the Explore view.

    ``data``: what :func:`explore_render` draws and ``event``, the run of the event-triggered law alone.
    """
    box, setting = data["box"], data["setting"]
    traj, event = data["traj"], data["event"]
    out = {}
    fig = plotting.agg_figure(figsize=(7, 5), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for i, ax in enumerate(axes):
        plotting.plot_state(ax, traj, i, polytope=box, label="switched (68)")
        ax.plot(event.t, event.x[:, i], "--", color=plotting.SAFE, lw=1, label="event-triggered (73) only")
    axes[0].legend(fontsize=8)
    axes[0].set_title("Figure 20: state trajectories")
    out["fig20_states"] = fig
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    plotting.plot_control(ax, traj.t, traj.u[:, 0], u_max=setting["u_max"], label="u (switched)")
    ax.plot(
        traj.updates, np.full(traj.updates.size, -1.1 * setting["u_max"]), "|", color="k", label="updates"
    )
    _mode_spans(ax, traj)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("Figure 21: control signal and update instants")
    out["fig21_control"] = fig
    fig, ax = plotting.new_figure(figsize=(6, 5), layout="constrained")
    plotting.plot_polytope(ax, box, label="state box")
    _draw_sets(_sets(ax), data)
    plotting.plot_phase(ax, traj, polytope=box)
    ax.relim()
    ax.autoscale_view()
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("Figure 22: phase portrait")
    out["fig22_phase"] = fig
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    for run, name in ((traj, "switched (68)"), (event, "event-triggered (73)")):
        ax.step(run.updates, np.arange(1, run.updates.size + 1), where="post", label=name)
    t = traj.t
    ax.plot(
        t, np.floor(t / setting["h_min"]) + 1, color=plotting.CONSTRAINT, ls="--", label="periodic at h_min"
    )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("updates sent")
    ax.legend(fontsize=8)
    ax.set_title("communication: updates sent")
    out["et_updates"] = fig
    fig = plotting.agg_figure(figsize=(8.4, 3.6), layout="constrained")
    explore_render(explore_figure(fig, box), data)
    out["et_explore"] = fig
    return out
