"""Drawings of case ``ip-example``: the Explore view and the counterparts of Figures 15–18.

The functions draw what the case computed (``design``, ``setting``, the runs and their sample logs,
the box ``box``); none of them solves or simulates. The tubes and the MPC shading are the generic ones
of :mod:`ccbook.views._intervals`.
"""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.views import plotting
from ccbook.views._intervals import MPC_COLOUR, plot_tube, shade_mpc, tube
from ccbook.views._status import setting_text

__all__ = ["explore_figure", "explore_render", "chapter4_figures"]


def explore_figure(fig, polytope):
    """The Explore panel's axes and empty artists (x1, x2 with tubes; phase plane; control)."""
    axes = fig.subplots(2, 2)
    fig.set_layout_engine("constrained")
    ax1, ax2, axp, axu = axes.ravel()
    plotting.plot_polytope(axp, polytope, label="X")
    for ax, i in ((ax1, 0), (ax2, 1)):
        ax.set_ylabel(f"$x_{i + 1}$")
        ax.set_xlabel("t [s]")
        for v in 1.0 / polytope.b[polytope.b[:, i] != 0, i]:
            ax.axhline(v, color=plotting.CONSTRAINT, ls="--", lw=1)
    axp.set_title("phase plane, ℛ projected on (x̄₁, x̄₂)")
    axu.set_title("control u(t)")
    return {
        "axes": (ax1, ax2, axp, axu),
        "tube": [None, None],
        "state": [None, None],
        "ell": None,
        "phase": None,
        "u": None,
        "shade": [None, None],
    }


def explore_render(artists, result) -> str:
    """Update the panel from ``result`` (design, setting, box, traj, log); draws every 10th step.

    The status gives the MPC's share of the samples, the inclusion violations and the largest |u|.
    """
    ax1, ax2, axp, axu = artists["axes"]
    log, design, setting, polytope = result["log"], result["design"], result["setting"], result["box"]
    traj = plotting.decimate(result["traj"], 1000)
    for k, ax in enumerate((ax1, ax2)):
        lo, hi = tube(traj, k)
        artists["tube"][k] = plot_tube(ax, traj.t, lo, hi=hi, artists=artists["tube"][k], label="[x̲, x̄]")
        if artists["state"][k] is None:
            (artists["state"][k],) = ax.plot(traj.t, traj.x[:, k], color="k", lw=1, label="x (not measured)")
        else:
            artists["state"][k].set_data(traj.t, traj.x[:, k])
        artists["shade"][k] = shade_mpc(ax, log, setting["h"], artists=artists["shade"][k])
        ax.relim()
        ax.autoscale_view()
    ell = Ellipsoid(design.matrices["R"])
    artists["ell"] = plotting.plot_ellipsoid(axp, ell, coords=(2, 3), artists=artists["ell"], label="ℛ")
    artists["phase"] = plotting.plot_phase(
        axp, traj, polytope=polytope, artists=artists["phase"], color="k", lw=1
    )
    artists["u"] = plotting.plot_control(
        axu, traj.t, traj.u[:, 0], u_max=setting["u_max"], artists=artists["u"]
    )
    for ax in (axp, axu):
        ax.relim()
        ax.autoscale_view()
    share = 1.0 - float(np.mean(log["mode"]))
    text = (
        f"{design.form} form; MPC on {share:.0%} of the samples; inclusion violations "
        f"{result['inclusion_violations']}; max |u| = {np.max(np.abs(result['traj'].u)):.2f}"
    )
    return text if "designed_at" not in result else f"{_shown(result)}; {text}"


def _shown(result) -> str:
    """Which design a re-check result shows: the previous setting's, judged at this one (or not yet)."""
    old, new = result["designed_at"], result["setting"]
    changed = [k for k in new if not np.array_equal(np.asarray(old[k]), np.asarray(new[k]))]
    where = setting_text(old, changed) or "the previous setting"
    if not result["design"].checks:
        verdict = "being re-checked here"
    else:
        verdict = "certified here too" if result["state"] == "certified" else "re-checked here"
    return f"design of {where} (previous), {verdict}; this setting's design is being solved"


def chapter4_figures(runs: dict, open_loop: dict, polytope, *, u_max: float) -> dict:
    """Figures 15–18 of the thesis, redrawn from runs computed by the case.

    Parameters
    ----------
    runs : dict
        h → {"design": Design, "switched": (traj, log), "mpc": (traj, log)}.
    open_loop : dict
        label → Trajectory of the plant with u = 0.
    polytope : Polytope
    u_max : float
    """
    out = {}
    fig, axes = plotting.new_figure(1, 2, figsize=(10, 3.6), layout="constrained")
    for (label, traj), style in zip(open_loop.items(), ("-", "--", ":")):
        for i, ax in enumerate(axes):
            ax.plot(traj.t, np.clip(traj.x[:, i], -20, 20), style, label=label)
    for i, ax in enumerate(axes):
        for v in 1.0 / polytope.b[polytope.b[:, i] != 0, i]:
            ax.axhline(v, color=plotting.CONSTRAINT, ls="--", lw=1)
        ax.set_ylim(-10, 20)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"$x_{i + 1}$ (clipped at 20)")
    axes[0].legend(fontsize=8)
    fig.suptitle("Fig. 15: open loop (u = 0) from x(0) = (5, 5)")
    out["fig15_open_loop"] = fig
    h_mid = 0.2 if 0.2 in runs else sorted(runs)[0]
    traj, log = runs[h_mid]["switched"]
    fig, axes = plotting.new_figure(1, 2, figsize=(10, 3.6), layout="constrained")
    for i, ax in enumerate(axes):
        lo, hi = tube(traj, i)
        plot_tube(ax, traj.t, lo, hi=hi, label="predicted [x̲, x̄]")
        ax.plot(traj.t, traj.x[:, i], color="k", lw=1, label="x")
        shade_mpc(ax, log, h_mid)
        for v in 1.0 / polytope.b[polytope.b[:, i] != 0, i]:
            ax.axhline(v, color=plotting.CONSTRAINT, ls="--", lw=1)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"$x_{i + 1}$")
    axes[0].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"Fig. 16: system and predictor, switched law, h = {h_mid:g}")
    out["fig16_trajectories"] = fig
    fig, axes = plotting.new_figure(1, len(runs), figsize=(3.2 * len(runs), 3.4), layout="constrained")
    for ax, (h, run) in zip(np.atleast_1d(axes), sorted(runs.items())):
        plotting.plot_polytope(ax, polytope)
        ell = Ellipsoid(run["design"].matrices["R"])
        plotting.plot_ellipsoid(ax, ell, coords=(2, 3), label="ℛ on (x̄₁, x̄₂)")
        plotting.plot_phase(ax, run["switched"][0], polytope=polytope, color="k", lw=1)
        plotting.plot_phase(ax, run["mpc"][0], polytope=polytope, color=MPC_COLOUR, lw=1, ls="--")
        ax.set_title(f"Fig. 17, h = {h:g}: switched (black), MPC always (dashed)", fontsize=8)
        ax.set_aspect("equal")
    np.atleast_1d(axes)[0].legend(fontsize=7, loc="lower left")
    out["fig17_phase"] = fig
    fig = plotting.agg_figure(figsize=(8, 1.9 * len(runs)), layout="constrained")
    axes = fig.subplots(len(runs), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (h, run) in zip(np.atleast_1d(axes), sorted(runs.items())):
        for mode, colour in (("switched", plotting.SAFE), ("mpc", MPC_COLOUR)):
            traj = run[mode][0]
            plotting.plot_control(
                ax, traj.t, traj.u[:, 0], u_max=u_max, label=f"u ({mode})", color=colour, lw=1
            )
        ax.set_ylabel(f"u, h = {h:g}")
    np.atleast_1d(axes)[0].legend(fontsize=7, loc="upper right", ncol=2)
    fig.suptitle("Fig. 18: control signals")
    out["fig18_controls"] = fig
    return out
