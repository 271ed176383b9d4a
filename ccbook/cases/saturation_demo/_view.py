"""Drawings of case ``saturation-demo``: the Explore view, Figure 3 (a barrier function) and the control.

The functions draw what the case computed (``design``, ``setting``, the runs, the box ``box``); none of
them solves or simulates.
"""

from __future__ import annotations

from ccbook.core.sets import Ellipsoid
from ccbook.views import plotting
from ccbook.views._status import fixed
from ccbook.views._steady import set_steady_data

__all__ = ["explore_figure", "explore_render", "figures"]


def explore_figure(fig, box) -> dict:
    """Phase plane (ℰ(R), the box ``box``, runs) on the left, the control from x0 on the right."""
    ax_phase, ax_u = fig.subplots(1, 2)
    plotting.plot_polytope(ax_phase, box, label="state box")
    artists = {"axes": (ax_phase, ax_u), "ellipse": None, "runs": [], "x0": None, "u": None}
    ax_phase.set_title("safe set ℰ(R) and runs from its boundary")
    ax_u.set_title("control from x0")
    return artists


def explore_render(artists, result) -> str:
    """Update the drawing in place from ``result`` (design, setting, box, runs, x0_run); the status line."""
    ax_phase, ax_u = artists["axes"]
    design, setting, box = result["design"], result["setting"], result["box"]
    safe = Ellipsoid(design.matrices["R"])
    artists["ellipse"] = plotting.plot_ellipsoid(ax_phase, safe, artists=artists["ellipse"], label="ℰ(R)")
    runs = result["runs"]
    while len(artists["runs"]) < len(runs):
        artists["runs"].append(
            plotting.plot_phase(ax_phase, runs[len(artists["runs"])], polytope=box, lw=0.8)
        )
    for art, traj in zip(artists["runs"], runs):
        plotting.plot_phase(ax_phase, traj, polytope=box, artists=art)
    for art in artists["runs"][len(runs) :]:
        for line in art.values():
            line.set_data([], [])
    x0_run = result["x0_run"]
    artists["x0"] = plotting.plot_phase(ax_phase, x0_run, polytope=box, artists=artists["x0"], color="k")
    u = x0_run.u[:, 0]
    artists["u"] = plotting.plot_control(ax_u, x0_run.t, u, u_max=setting["u_max"], artists=artists["u"])
    # round view limits (views.steady): a slider step rarely moves them, so the panel blits
    set_steady_data(ax_u, x=False)
    ax_u.autoscale_view()  # the time axis
    set_steady_data(ax_phase)
    K = design.matrices["K"][0]
    return (
        f"K = {fixed(K, 3)}, area of ℰ(R) = {design.scalars['volume']:.3f}, "
        f"x0ᵀRx0 = {design.checks['x0_in_safe_set'].value:.3f}"
    )


def figures(data, explore_figsize) -> dict:
    """The thesis's Figure 3 (a barrier Lyapunov function, over ℰ(R)), the Explore view and the control.

    ``data``: what :func:`explore_render` draws and ``controls``, name → the run of that controller.
    """
    design, setting = data["design"], data["setting"]
    fig, axes = plotting.new_figure(1, 2, figsize=(8.4, 3.6), layout="constrained")
    plotting.plot_barrier(axes[0], axes[1], Ellipsoid(design.matrices["R"]))
    out = {"fig03_blf": fig}
    fig = plotting.agg_figure(figsize=explore_figsize, layout="constrained")
    explore_render(explore_figure(fig, data["box"]), data)
    out["saturation_demo_explore"] = fig
    fig, ax = plotting.new_figure()
    for (name, traj), style in zip(data["controls"].items(), ({}, {"ls": "--"})):
        plotting.plot_control(ax, traj.t, traj.u[:, 0], u_max=setting["u_max"], label=f"u ({name})", **style)
    ax.legend()
    out["saturation_demo_control"] = fig
    return out
