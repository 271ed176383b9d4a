"""Drawings of case ``omr``: the Explore view and the counterparts of Figures 23–30.

The functions draw what the case computed (``design``, ``setting``, the run ``traj``, the references
``refs``, the workspace ``box`` (92) and the boxes ``groups`` (95) of the design groups); none of them
solves or simulates.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.views import plotting
from ccbook.views._steady import set_steady_data

__all__ = ["explore_figure", "explore_render", "figures"]

_AXES = {
    "x": (0, "xy", "x [m]", "ẋ [m/s]"),
    "y": (1, "xy", "y [m]", "ẏ [m/s]"),
    "theta": (2, "theta", "θ [rad]", "θ̇ [rad/s]"),
}
_REF = {"color": "k", "lw": 0.8, "ls": "--"}
_FORCE_UNIT = {"xy": "N", "theta": "N m"}  # τ_1, τ_2 are forces, τ_3 a torque (generalised forces of (90))


def _sets(design, setting, group):
    """ℰ(R) and ℰ(P_r) (P_r = P/r̄²) of one design group, in z = (q, q̇, x_r)."""
    r_bar = max(abs(setting["ref_amp"]), 1e-9)
    return Ellipsoid(design.matrices[f"R_{group}"]), Ellipsoid(design.matrices[f"P_{group}"] / r_bar**2)


def _steady_limits(err) -> tuple[float, float]:
    """Limits ±L of the error plot: L ≥ 1.05 max|e| rounded up to a tenth, never a whole number.

    Between 0.1 and 10 every such L prints with three characters ("0.7", "2.1"), so the panel's
    layout (:func:`ccbook.views._canvas.prepare_draw`) stays while a slider moves the run.
    """
    finite = np.abs(err[np.isfinite(err)])
    peak = 1.05 * float(np.max(finite)) if finite.size else 1.0
    limit = max(math.ceil(peak * 10.0) / 10.0, 0.1)
    return (-limit - 0.1, limit + 0.1) if limit == round(limit) else (-limit, limit)


def _block(traj, j):
    """The subsystem z_j = (q_j, q̇_j, x_rj) of a run, as a trajectory-like object."""
    return SimpleNamespace(t=traj.t, x=traj.x[:, 3 * j : 3 * j + 3])


def _fig_sets(data, axis):
    j, group, qlabel, vlabel = _AXES[axis]
    safe, attractive = _sets(data["design"], data["setting"], group)
    box = data["groups"][group]
    fig, ax = plotting.new_figure(figsize=(6, 4.5), layout="constrained")
    plotting.plot_polytope(ax, box, coords=(0, 1), label="constraints (95)")
    plotting.plot_ellipsoid(ax, safe, (0, 1), label="ℰ(R) (shadow)")
    plotting.plot_ellipsoid(ax, attractive, (0, 1), color=plotting.ATTRACTIVE, label="ℰ(P_r) (shadow)")
    plotting.plot_phase(ax, _block(data["traj"], j), (0, 1), polytope=box, lw=0.8, label="trajectory")
    ax.set_xlabel(qlabel)
    ax.set_ylabel(vlabel)
    _legend_outside(ax)
    return fig


def _legend_outside(ax, below: bool = False):
    """The legend beside (or below) the axes, where it covers no constraint line."""
    if below:
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3)
    else:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def _fig_controls(data, axis):
    """τ_j, τ_jL = σ(u0) and τ_jI with the levels ±τ_max, ±τ_Lmax (u0max) and ±τ_Imax they must stay in.

    τ_jI chatters (the discontinuous ISM switches every step): it is drawn as its min–max band per bin
    with the bin mean (its equivalent control) as the line, and the legend says so.
    """
    j, group, _, _ = _AXES[axis]
    traj, setting = data["traj"], data["setting"]
    unit = _FORCE_UNIT[group]
    fig, ax = plotting.new_figure(figsize=(7.5, 4.2), layout="constrained")
    tau_max = setting[f"tau_max_{group}"]
    plotting.plot_control(ax, traj.t, traj.u[:, j], u_max=tau_max, label=f"τ_{j + 1} (limits ±τ_max dashed)")
    levels = {"L": data["design"].scalars[f"u0max_{group}"], "I": setting[f"tau_Imax_{group}"]}
    for key, name, color in (("u_0", "L", plotting.ATTRACTIVE), ("u_I", "I", "#9467bd")):
        signal = traj.signals.get(f"{key}[{axis}]")
        if signal is not None:
            label = f"τ_{j + 1}{name}" + (
                " (band: min–max of the chattering, line: mean)" if name == "I" else ""
            )
            plotting.plot_control(ax, traj.t, signal, label=label, color=color, lw=0.8)
        for sign in (1, -1):
            ax.axhline(
                sign * levels[name],
                color=color,
                ls=":",
                lw=1,
                label=f"±τ_{name}max = {levels[name]:.4g} {unit}" if sign > 0 else "_nolegend_",
            )
    ax.set_ylabel(f"τ_{j + 1}L, τ_{j + 1}I, τ_{j + 1} [{unit}]")
    ax.set_xlabel("t [s]")
    _legend_outside(ax, below=True)
    return fig


def _fig_state(data, axis):
    j, group, qlabel, _ = _AXES[axis]
    traj = data["traj"]
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    ref = data["refs"][j]
    plotting.plot_state(ax, traj, 3 * j, polytope=data["box"], label=qlabel.split()[0])
    ax.plot(plotting.decimate(traj.t), plotting.decimate(ref.values(traj.t)), label="reference", **_REF)
    ax.set_ylabel(qlabel)
    _legend_outside(ax)
    return fig


def _fig_plane(data):
    traj, box, refs = data["traj"], data["box"], data["refs"]
    fig, ax = plotting.new_figure(figsize=(5.5, 5), layout="constrained")
    plotting.plot_polytope(ax, box, coords=(0, 3), label="workspace (92)")
    ax.plot(refs[0].values(traj.t), refs[1].values(traj.t), label="reference", **_REF)
    plotting.plot_phase(ax, traj, (0, 3), polytope=box, lw=1.0, label="robot")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    _legend_outside(ax)
    return fig


def figures(data) -> dict:
    """Counterparts of Figures 23–30 from ``data``: the design, the run and the sets' boxes."""
    return {
        "fig23_sets_x": _fig_sets(data, "x"),
        "fig24_sets_theta": _fig_sets(data, "theta"),
        "fig25_controls_x": _fig_controls(data, "x"),
        "fig26_controls_theta": _fig_controls(data, "theta"),
        "fig27_plane": _fig_plane(data),
        "fig28_x": _fig_state(data, "x"),
        "fig29_y": _fig_state(data, "y"),
        "fig30_theta": _fig_state(data, "theta"),
    }


def explore_figure(fig) -> dict:
    """The x–y plane with the workspace, the tracking errors, and the x–ẋ shadow of the sets."""
    ax_p, ax_e, ax_s = fig.subplots(1, 3)
    ax_p.set_title("path in the x–y plane")
    ax_e.set_title("errors e = r − q")
    ax_e.set_xlabel("t [s]")
    ax_e.set_ylabel("e [m], [rad]")
    ax_s.set_title("x–ẋ: ℰ(R), ℰ(P_r), box")
    for ax in (ax_p, ax_e, ax_s):
        ax.locator_params(nbins=4)
    return {
        "axes": (ax_p, ax_e, ax_s),
        "box": None,
        "box_key": None,
        "path": None,
        "err": None,
        "R": None,
        "Pr": None,
        "zx": None,
    }


def _shadow_key(polytope, coords) -> bytes:
    """What decides the shadow of ``polytope`` on ``coords``.

    When no face involves both these coordinates and others, the shadow is the polygon of the faces on
    these coordinates alone (the other faces hold at 0, which every ``Polytope`` contains), and those
    faces decide it; otherwise every face does.
    """
    involved = polytope.b != 0
    inside = involved[:, list(coords)].any(axis=1)
    outside = np.delete(involved, list(coords), axis=1).any(axis=1)
    faces = polytope.b if np.any(inside & outside) else polytope.b[inside]
    return faces.tobytes()


def _draw_shadows(artists, shadows) -> None:
    """Draw each (axes, polytope, coords) shadow again only when it changed (a slider moves few of them).

    ``artists["box"]`` holds the patches, ``artists["box_key"]`` what decided each.
    """
    patches = artists["box"] = artists["box"] or [None] * len(shadows)
    keys = artists["box_key"] = artists["box_key"] or [None] * len(shadows)
    for k, (ax, polytope, coords) in enumerate(shadows):
        key = _shadow_key(polytope, coords)
        if keys[k] != key:
            if patches[k] is not None:
                patches[k].remove()
            patches[k], keys[k] = plotting.plot_polytope(ax, polytope, coords=coords), key


def explore_render(artists, result) -> str:
    """Update the drawing in place; returns the gains and the worst face (the panel names the state)."""
    ax_p, ax_e, ax_s = artists["axes"]
    design, traj, setting, err = result["design"], result["traj"], result["setting"], result["errors"]
    box, xy_box = result["box"], result["groups"]["xy"]
    worst = float(np.max(box.max_constraint(traj.x)))
    # breaches are looked for (on the full run) only when a face is broken; the xy faces on z_x
    # are faces of the box, so a run inside the box breaks none of them either
    broken = worst > 1.0 + 1e-12
    _draw_shadows(artists, ((ax_p, box, (0, 3)), (ax_s, xy_box, (0, 1))))
    artists["path"] = plotting.plot_phase(
        ax_p, traj, (0, 3), polytope=box if broken else None, artists=artists["path"], lw=1
    )
    t = plotting.decimate(traj.t)
    if artists["err"] is None:
        artists["err"] = [
            ax_e.plot(t, plotting.decimate(err[:, j]), lw=1, label=name)[0]
            for j, name in enumerate(("e_x", "e_y", "e_θ"))
        ]
        ax_e.legend(fontsize=7, loc="upper right")
    for j, line in enumerate(artists["err"]):
        line.set_data(t, plotting.decimate(err[:, j]))
    safe, attractive = _sets(design, setting, "xy")
    artists["R"] = plotting.plot_ellipsoid(ax_s, safe, (0, 1), artists=artists["R"])
    artists["Pr"] = plotting.plot_ellipsoid(
        ax_s, attractive, (0, 1), artists=artists["Pr"], color=plotting.ATTRACTIVE
    )
    artists["zx"] = plotting.plot_phase(
        ax_s, _block(traj, 0), (0, 1), polytope=xy_box if broken else None, artists=artists["zx"], lw=0.8
    )
    for ax, (xl, yl) in zip((ax_p, ax_s), (("x [m]", "y [m]"), ("x [m]", "ẋ [m/s]"))):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
    # round view limits (views.steady): a slider step rarely moves them, so the panel blits
    for ax in (ax_p, ax_s):
        set_steady_data(ax)
    ax_e.relim()
    ax_e.autoscale_view()  # the time axis
    ax_e.set_ylim(*_steady_limits(err))
    return (
        f"{design.form} form. K_xy = {np.round(design.matrices['K_xy'][0], 2).tolist()}, "
        f"K_θ = {np.round(design.matrices['K_theta'][0], 2).tolist()}; max b·z over the run = {worst:.3f}"
    )
