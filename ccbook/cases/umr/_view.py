"""Drawings of cases ``umr-lemniscate`` and ``umr-sine``: the Explore view and Figures 33-41.

Every figure shows two runs side by side: the workbook's certified setting and the thesis's setting
(printed numbers and start, not certified), labelled as such. The functions draw what the case computed
(settings, designs, runs, the reference curve); none of them solves or simulates.
"""

from __future__ import annotations

import math

import numpy as np

from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.views import plotting
from ccbook.views._steady import nice_ceil, set_steady

__all__ = ["explore_figure", "explore_render", "figures", "budget_html", "workspace_polytope"]

_WIDTH = 8.4  # inches at 100 dpi: 840 px, the notebook's width


def workspace_polytope(setting) -> Polytope:
    """|x| ≤ x_wall, |y| ≤ y_wall on the pose (x, y, θ)."""
    xw, yw = setting["x_wall"], setting["y_wall"]
    return Polytope(np.array([[1 / xw, 0, 0], [-1 / xw, 0, 0], [0, 1 / yw, 0], [0, -1 / yw, 0]]))


def figures(runs, names, title, reference_class, printed=None) -> dict:
    """Counterparts of Figures 33-37 (lemniscate) or 38-41 (sine), name → Figure.

    ``runs``: label → (setting, design, trajectory) of the certified and the thesis's setting; ``names``
    the figure names, ``title`` the case's title, ``reference_class`` its reference curve (of ω0);
    ``printed`` the thesis's printed R and P, drawn in the thesis setting's column of the ellipsoid figure
    (Figures 36, 40 show the printed design's sets).
    """
    draw = {"states": _fig_states, "path": _fig_path, "controls": _fig_controls, "norms": _fig_norms}
    kinds = ("states", "path", "controls", "ellipsoids", "norms")
    if len(names) == 4:  # the sine: one figure for the states and the path
        kinds = ("path", "controls", "ellipsoids", "norms")
    figs = {}
    for name, kind in zip(names, kinds):
        fig = plotting.agg_figure(figsize=(_WIDTH, 3.6), dpi=100, layout="constrained")
        if kind == "ellipsoids":
            _fig_ellipsoids(fig, runs, printed)
        else:
            draw[kind](fig, runs, reference_class)
        fig.suptitle(f"{name}: {title}", fontsize=9)
        figs[name] = fig
    return figs


def _columns(fig, runs, rows=1, **kw):
    axes = fig.subplots(rows, len(runs), squeeze=False, **kw)
    for k, (label, (_, design, _)) in enumerate(runs.items()):
        state = "certified" if design.certified else f"NOT certified ({len(design.failures())} failed)"
        axes[0, k].set_title(f"{label}: {state}", fontsize=8)
    return axes


def _fig_states(fig, runs, reference_class):
    axes = _columns(fig, runs, rows=3, sharex=True)
    for k, (p, _, traj) in enumerate(runs.values()):
        ref = reference_class(p["omega0"]).sample(traj.t)
        for i, (key, name) in enumerate((("x", "x [m]"), ("y", "y [m]"), ("theta", "θ [rad]"))):
            ax = axes[i, k]
            ax.plot(traj.t, ref[key], color=plotting.CONSTRAINT, ls=":", label="reference")
            ax.plot(
                traj.t, traj.x[:, i] if i < 2 else np.unwrap(traj.x[:, 2]), color=plotting.SAFE, label="robot"
            )
            ax.set_ylabel(name)
        for i, wall in ((0, p["x_wall"]), (1, p["y_wall"])):
            if wall < 10:
                for s in (1, -1):
                    label = "workspace wall" if s == 1 else "_nolegend_"
                    axes[i, k].axhline(s * wall, color=plotting.WARNING, ls="--", lw=0.8, label=label)
        axes[2, k].set_xlabel("t [s]")
    fig.legend(*axes[0, 0].get_legend_handles_labels(), fontsize=7, loc="outside lower center", ncol=3)


def _fig_path(fig, runs, reference_class):
    axes = _columns(fig, runs)
    for k, (p, _, traj) in enumerate(runs.values()):
        ax = axes[0, k]
        ref = reference_class(p["omega0"]).sample(traj.t, heading=False)
        ax.plot(ref["x"], ref["y"], color=plotting.CONSTRAINT, ls=":", label="reference")
        plotting.plot_phase(ax, traj, (0, 1), polytope=workspace_polytope(p), color=plotting.SAFE)
        ax.axhline(p["y_wall"], color=plotting.WARNING, ls="--", lw=0.8)
        ax.axhline(-p["y_wall"], color=plotting.WARNING, ls="--", lw=0.8)
        ax.set_ylim(-1.08 * p["y_wall"], 1.08 * p["y_wall"])
        if p["x_wall"] < 10:
            ax.axvline(p["x_wall"], color=plotting.WARNING, ls="--", lw=0.8)
            ax.axvline(-p["x_wall"], color=plotting.WARNING, ls="--", lw=0.8)
        ax.set(xlabel="x [m]", ylabel="y [m]")


def _fig_controls(fig, runs, reference_class):
    axes = _columns(fig, runs, rows=2, sharex=True)
    for k, (p, _, traj) in enumerate(runs.values()):
        plotting.plot_control(axes[0, k], traj.t, traj.u[:, 0], u_max=p["v_max"], label="v [m/s]")
        plotting.plot_control(axes[1, k], traj.t, traj.u[:, 1], u_max=p["omega_max"], label="ω [rad/s]")
        for ax, lim in ((axes[0, k], p["v_max"]), (axes[1, k], p["omega_max"])):
            top = 1.15 * max(lim, float(np.max(np.abs(ax.lines[0].get_ydata()))))
            ax.set_ylim(-top, top)


def _fig_ellipsoids(fig, runs, printed=None):
    """e(t) in the e2–e3 plane with ℰ(R) (solid) and ℰ(P) (dashed).

    The design's sets, the printed ones in the thesis setting's column when ``printed`` is given.
    Coincident sets stay distinguishable by their line styles, and the legend says when they coincide.
    """
    axes = _columns(fig, runs, rows=1)
    for k, (label, (_, design, traj)) in enumerate(runs.items()):
        ax = axes[0, k]
        e = np.column_stack([traj.signals[f"e{i}"] for i in (1, 2, 3)])
        ax.plot(
            plotting.decimate(e[:, 1]),
            plotting.decimate(e[:, 2]),
            color=plotting.TRAJECTORY,
            lw=1,
            label="e(t)",
        )
        ax.plot([e[0, 1]], [e[0, 2]], "o", color=plotting.TRAJECTORY, ms=4)
        use_printed = printed is not None and label.startswith("thesis")
        R, P = (printed["R"], printed["P"]) if use_printed else (design.matrices["R"], design.matrices["P"])
        which = "printed " if use_printed else ""
        gap = _radial_gap(R, P)
        plotting.plot_ellipsoid(ax, Ellipsoid(R), (1, 2), lw=2.2, label=f"{which}ℰ(R)")
        plotting.plot_ellipsoid(
            ax,
            Ellipsoid(P),
            (1, 2),
            color=plotting.ATTRACTIVE,
            ls="--",
            lw=1.2,
            label=f"{which}ℰ(P)" + (f" = ℰ(R) (radii within {100 * gap:.2g} %)" if gap < 0.02 else ""),
        )
        ax.set(xlabel="e2 [m]", ylabel="e3 [m]")
        ax.locator_params(nbins=5)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))


def _radial_gap(R, P) -> float:
    """Largest relative difference of the radii of the e2–e3 shadows of ℰ(R) and ℰ(P), over 360 directions."""
    d = np.array([np.cos(np.linspace(0, np.pi, 360)), np.sin(np.linspace(0, np.pi, 360))])
    radius = [1 / np.sqrt(np.einsum("ik,ij,jk->k", d, Ellipsoid(M).project((1, 2)).P, d)) for M in (R, P)]
    return float(np.max(np.abs(radius[0] - radius[1]) / radius[0]))


def _fig_norms(fig, runs, reference_class):
    axes = _columns(fig, runs, rows=2, sharex=True)
    for k, (_, _, traj) in enumerate(runs.values()):
        exy = np.hypot(traj.signals["e2"], traj.signals["e3"])
        axes[0, k].semilogy(traj.t, np.maximum(exy, 1e-9), color=plotting.SAFE)
        axes[0, k].set_ylabel("‖(e_x, e_y)‖ [m]")
        axes[1, k].semilogy(traj.t, np.maximum(np.degrees(np.abs(traj.signals["e1"])), 1e-9))
        axes[1, k].set(ylabel="|e_θ| [deg]", xlabel="t [s]")


def budget_html(budget, e0: float, kappa: float) -> str:
    """Theorem 4's budget chain (115) as a line of HTML: where the certificate ends, and why.

    ``budget``: (τ̄, u0 max, u_I max, F_max, A_max, r_e) of :func:`ccbook.methods.ism._theorem4.budget`;
    ``e0`` = ‖e(0)‖, ``kappa`` the reaching margin κ.
    """
    tau, u0max, u_i, fm, am, radius = budget
    verdict = (
        f"‖e‖ ≤ r_e = {radius:.4f} on ℰ(R); ‖e(0)‖ = {e0:.4f}"
        if radius > 0
        else f"<b style='color:{plotting.WARNING}'>no certificate: min u_I max = {np.min(u_i):.3f} "
        f"&lt; κ + F_max = {kappa + fm:.3f}</b>"
    )
    return (
        "<div style='font-size:85%'>Budget (115): τ̄ = "
        f"({tau[0]:.3f}, {tau[1]:.3f}), u0 max = ({u0max[0]:.3f}, {u0max[1]:.3f}), u_I max = "
        f"({u_i[0]:.3f}, {u_i[1]:.3f}); F_max = {fm:.3f}, A_max = {am:.3f}; {verdict}</div>"
    )


# The Explore panel
def explore_figure(fig):
    """Path in the workspace, tracking errors, wheel commands (840 px wide)."""
    fig.set_size_inches(_WIDTH, 3.2)
    axes = fig.subplots(1, 3)
    for ax, title in zip(
        axes, ("path, reference, walls", "‖(e_x, e_y)‖ [m], |e_θ| [rad]", "v, ω (limits dashed)")
    ):
        ax.set_title(title, y=1.0)  # a fixed title height: no search for the room above the ticks
    axes[0].set(xlabel="x [m]", ylabel="y [m]")
    axes[1].set(xlabel="t [s]", ylabel="error")
    axes[2].set(xlabel="t [s]", ylabel="v [m/s], ω [rad/s]")
    for ax in axes:
        ax.locator_params(nbins=4)
    walls = [axes[0].axhline(0.0, color=plotting.WARNING, ls="--", lw=0.8) for _ in (1, -1)]
    walls += [axes[0].axvline(0.0, color=plotting.WARNING, ls="--", lw=0.8) for _ in (1, -1)]
    (ref,) = axes[0].plot([], [], color=plotting.CONSTRAINT, ls=":")
    (exy,) = axes[1].plot([], [], color=plotting.SAFE)
    (eth,) = axes[1].plot([], [], color=plotting.ATTRACTIVE)
    return {
        "axes": axes,
        "ref": ref,
        "path": None,
        "walls": walls,
        "exy": exy,
        "eth": eth,
        "v": None,
        "w": None,
        "drawn": {},
    }


def explore_render(artists, result) -> str:
    """Redraw from ``result`` (design, setting, reference, traj); the text gives ζ, e(0)'s level, ‖e_xy‖.

    The reference and the walls move only when their parameters change; the lines are decimated
    and the view limits are round numbers (:mod:`ccbook.views._steady`), so the panel rarely lays
    the figure out again.
    """
    ax_p, ax_e, ax_u = artists["axes"]
    design, setting, reference = result["design"], result["setting"], result["reference"]
    traj = plotting.decimate(result["traj"], 800)
    drawn = artists["drawn"]
    first = artists["path"] is None
    key = (setting["omega0"], setting["t_final"], type(reference).__name__)
    if drawn.get("ref") != key:
        ref = reference.sample(np.linspace(0.0, setting["t_final"], 800), heading=False)
        artists["ref"].set_data(ref["x"], ref["y"])
        drawn["ref"] = key
    artists["path"] = plotting.plot_phase(
        ax_p,
        traj,
        (0, 1),
        polytope=workspace_polytope(setting),
        artists=artists["path"],
        color=plotting.SAFE,
    )
    xw, yw = setting["x_wall"], setting["y_wall"]
    for line, value in zip(artists["walls"], (yw, -yw, xw, -xw)):
        (line.set_ydata if line in artists["walls"][:2] else line.set_xdata)([value, value])
    for line in artists["walls"][2:]:
        line.set_visible(xw < 10)
    exy = np.hypot(traj.signals["e2"], traj.signals["e3"])
    eth = np.abs(traj.signals["e1"])
    artists["exy"].set_data(traj.t, exy)
    artists["eth"].set_data(traj.t, eth)
    artists["v"] = plotting.plot_control(
        ax_u, traj.t, traj.u[:, 0], u_max=setting["v_max"], artists=artists["v"], label="v"
    )
    artists["w"] = plotting.plot_control(
        ax_u,
        traj.t,
        traj.u[:, 1] / setting["omega_max"] * setting["v_max"],
        u_max=setting["v_max"],
        artists=artists["w"],
        label="ω·v_max/ω_max",
        color=plotting.ATTRACTIVE,
        lw=0.8,
    )
    if first:  # the helpers label their axes with generic names when they create the lines
        ax_p.set(xlabel="x [m]", ylabel="y [m]")
        ax_u.set_ylabel("v [m/s], ω [rad/s]")
    reach_x = float(np.max(np.abs(traj.x[:, 0])))
    reach_y = max(yw, float(np.max(np.abs(traj.x[:, 1]))))
    if xw < 10:
        set_steady(ax_p, x=max(xw, reach_x), y=reach_y)
    else:  # the hallway: x runs along the reference
        x_lo, x_hi = float(np.min(traj.x[:, 0])), float(np.max(traj.x[:, 0]))
        pad = 0.05 * max(x_hi - x_lo, 1.0)
        ax_p.set_xlim(math.floor(x_lo - pad), math.ceil(x_hi + pad))
        set_steady(ax_p, y=reach_y)
    ax_e.set_xlim(traj.t[0], traj.t[-1])
    ax_e.set_ylim(0.0, nice_ceil(1.05 * max(float(exy.max()), float(eth.max()))))
    ax_u.set_xlim(traj.t[0], traj.t[-1])
    set_steady(ax_u, y=setting["v_max"], margin=1.3)  # the v_max slider moves no view limit at each step
    s = design.scalars
    return (
        f"{design.form} form; ζ peak {s['zeta_peak']:.3g}, "
        f"e(0)ᵀRe(0) = {design.checks['e0_in_safe_set'].value:.3g}; mean ‖e_xy‖ = {exy.mean():.4f} m"
    )
