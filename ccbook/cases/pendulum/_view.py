"""Drawings of case ``pendulum``: the Explore view and the counterparts of Figures 5–13.

The functions draw what the case computed (``design``, ``setting``, runs, the box ``box``); none of
them solves or simulates.
"""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.views import plotting
from ccbook.views._status import fixed
from ccbook.views._steady import set_steady, set_steady_data

__all__ = ["explore_figure", "explore_render", "figures", "sliding_figure"]

_LABELS = {"ism": "ISM", "ism-continuous": "ISM_c", "linear": "u = Kz"}
# The runs' colours differ from the sets' (ℰ(R) in SAFE blue, ℰ(P_r) in ATTRACTIVE green) and from WARNING.
_STYLES = {
    "ism": {"color": "#000000"},
    "ism-continuous": {"color": "#ff7f0e", "ls": "--"},
    "linear": {"color": "#8c564b", "ls": ":"},
}
_UNITS = ("x₁ [rad]", "x₂ [rad/s]", "x_r [rad·s]")
_ZOOM = 0.05  # length [s] of the zoomed window on the chattering control


def _sets(design, setting):
    """ℰ(R) and ℰ(P_r) (P_r = P / r²) of a design."""
    r = setting["r"] if setting["r"] != 0 else 1.0
    return Ellipsoid(design.matrices["R"]), Ellipsoid(design.matrices["P"] / r**2)


def explore_figure(fig, box):
    """The x1–x2 shadow with the sets and the box ``box``, the regulation error, and the controls."""
    axes = fig.subplots(1, 3)
    ax_p, ax_e, ax_u = axes
    plotting.plot_polytope(ax_p, box, coords=(0, 1))
    ax_p.set_title("ℰ(R_p), ℰ(P_r,p), box", fontsize=9)
    ax_e.axhline(0.0, color="k", lw=0.6)
    ax_e.set_xlabel("t [s]")
    ax_e.set_ylabel("e_y = r − x₁ [rad]")
    ax_u.set_title("u (blue), σ(u0), u_I", fontsize=9)
    for ax in axes:
        ax.locator_params(nbins=4)  # fewer tick labels: text is most of a redraw
    return {
        "axes": axes,
        "box": box,
        "R": None,
        "Pr": None,
        "path": None,
        "err": None,
        "u": None,
        "u0": None,
        "uI": None,
    }


def explore_render(artists, result) -> str:
    """Update the drawing in place from ``result`` (design, setting, traj); returns the status text."""
    ax_p, ax_e, ax_u = artists["axes"]
    design, traj, setting = result["design"], result["traj"], result["setting"]
    safe, attractive = _sets(design, setting)
    artists["R"] = plotting.plot_ellipsoid(ax_p, safe, (0, 1), artists=artists["R"])
    artists["Pr"] = plotting.plot_ellipsoid(
        ax_p, attractive, (0, 1), artists=artists["Pr"], color=plotting.ATTRACTIVE
    )
    artists["path"] = plotting.plot_phase(
        ax_p, traj, (0, 1), polytope=artists["box"], artists=artists["path"], lw=1
    )
    t, err = plotting.decimate(traj.t), plotting.decimate(setting["r"] - traj.x[:, 0])
    if artists["err"] is None:
        (artists["err"],) = ax_e.plot(t, err, color=plotting.SAFE)
    artists["err"].set_data(t, err)
    artists["u"] = plotting.plot_control(
        ax_u, traj.t, traj.u[:, 0], u_max=setting["u_max"], artists=artists["u"]
    )
    for key, signal, color in (("u0", "u_0", plotting.ATTRACTIVE), ("uI", "u_I", "#9467bd")):
        artists[key] = plotting.plot_control(
            ax_u, traj.t, traj.signals[signal], artists=artists[key], label=signal, color=color, lw=0.8
        )
    # round view limits (views.steady): a slider step rarely moves them, so the panel blits
    set_steady_data(ax_p)
    set_steady_data(ax_e, x=False)
    ax_e.autoscale_view()  # the time axis
    top = max(setting["u_max"], float(np.max(np.abs(traj.u))), float(np.max(np.abs(traj.signals["u_I"]))))
    ax_u.set_xlim(traj.t[0], traj.t[-1])
    set_steady(ax_u, y=top, margin=1.1)
    ax_u.set_ylabel("u [N m]")
    ax_p.set_xlabel("x₁ [rad]")
    ax_p.set_ylabel("x₂ [rad/s]")
    s = design.scalars
    z0_level = design.checks["x0_in_safe_set"].value
    K = design.matrices["K"][0]
    return (
        f"{design.form} form: K = {fixed(K)}, u_Imax = {s['u_Imax']:.3f}, "
        f"u0max = {s['u0max']:.3f}, z(0)ᵀRz(0) = {z0_level:.3f}"
    )


def figures(data) -> dict:
    """Counterparts of Figures 5–13 from ``data``: ``design``, ``setting``, ``box`` and ``runs``.

    ``runs`` maps each controller (``ism``, ``ism-continuous``, ``linear``) to its trajectory.
    """
    design, setting, runs, box = data["design"], data["setting"], data["runs"], data["box"]
    out = {}
    for number, i, label in ((5, 0, "x1"), (6, 1, "x2"), (7, 2, "xr")):
        fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
        for name, traj in runs.items():
            plotting.plot_state(ax, traj, i, polytope=box, label=_LABELS[name], **_STYLES[name])
        if i == 0:
            ax.axhline(setting["r"], color="k", lw=0.6, label="r")
        ax.set_ylabel(_UNITS[i])
        ax.set_title(f"Figure {number}: {_UNITS[i].split()[0]}(t)")
        ax.legend(fontsize=8, loc="upper right")
        out[f"fig{number:02d}_{label}"] = fig
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    for name, traj in runs.items():
        ax.plot(traj.t, setting["r"] - traj.x[:, 0], label=_LABELS[name], **_STYLES[name])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("e_y = r − x₁ [rad]")
    ax.set_title("Figure 8: regulation error")
    ax.legend(fontsize=8, loc="upper right")
    out["fig08_error"] = fig
    for number, name in ((9, "ism"), (10, "ism-continuous"), (11, "linear")):
        out[f"fig{number:02d}_controls_{name.replace('-', '_')}"] = _controls(
            runs[name], setting, name, number
        )
    out["fig12_3d"] = _fig12(design, setting, runs)
    out["fig13_projection"] = _fig13(design, setting, runs, box=box)
    return out


def _fig12(design, setting, runs):
    safe, attractive = _sets(design, setting)
    fig = plotting.agg_figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    plotting.plot_ellipsoid3d(ax, safe)
    plotting.plot_ellipsoid3d(ax, attractive, color=plotting.ATTRACTIVE, alpha=0.3)
    for name, traj in runs.items():
        ax.plot(traj.x[:, 0], traj.x[:, 1], traj.x[:, 2], label=_LABELS[name], **_STYLES[name])
    ax.set_xlabel(_UNITS[0])
    ax.set_ylabel(_UNITS[1])
    ax.set_zlabel(_UNITS[2])
    ax.set_title("Figure 12: ℰ(R), ℰ(P_r) and the runs")
    ax.legend(fontsize=8, loc="upper right")
    return fig


def _fig13(design, setting, runs, *, box):
    safe, attractive = _sets(design, setting)
    fig, ax = plotting.new_figure(figsize=(6, 5), layout="constrained")
    plotting.plot_polytope(ax, box, coords=(0, 1))
    plotting.plot_ellipsoid(ax, safe, (0, 1), label="ℰ(R_p)")
    plotting.plot_ellipsoid(ax, attractive, (0, 1), color=plotting.ATTRACTIVE, label="ℰ(P_r,p)")
    for name, traj in runs.items():
        plotting.plot_phase(ax, traj, (0, 1), polytope=box, label=_LABELS[name], **_STYLES[name])
    ax.set_xlabel(_UNITS[0])
    ax.set_ylabel(_UNITS[1])
    ax.set_title("Figure 13: projection on (x₁, x₂)")
    ax.legend(fontsize=8, loc="upper right")
    return fig


def _controls(traj, setting, name, number):
    """Figure ``number`` (9–11): u, σ(u₀) and u_I of the run of controller ``name``.

    A chattering signal is drawn as its envelope (thin lines at the minimum and maximum per bin) and
    its mean per bin, with the raw signal over a short window in a zoomed inset.
    """
    fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
    series = [("u", traj.u[:, 0], "#000000")]
    if name != "linear":
        series += [
            ("σ(u₀)", traj.signals["u_0"], plotting.ATTRACTIVE),
            ("u_I", traj.signals["u_I"], "#9467bd"),
        ]
    for label, y, color in series:
        tb, lo, hi, mean = plotting.envelope(traj.t, y, 200)
        ax.plot(tb, mean, color=color, lw=1.3, label=f"{label} (mean per bin)")
        chatter = np.max(hi - lo) > 1e-3 * max(1.0, np.max(np.abs(y)))
        if chatter:
            ax.plot(tb, lo, color=color, lw=0.5, alpha=0.6, label=f"{label} min / max")
            ax.plot(tb, hi, color=color, lw=0.5, alpha=0.6)
    for sign in (1, -1):
        ax.axhline(sign * setting["u_max"], color=plotting.CONSTRAINT, ls="--", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("u [N m]")
    ax.set_title(f"Figure {number}: controls, {_LABELS[name]}")
    ax.legend(fontsize=7, loc="lower right", ncol=2)
    if name == "ism":
        t0 = 0.5 * traj.t[-1]
        cut = (traj.t >= t0) & (traj.t <= t0 + _ZOOM)
        inset = ax.inset_axes([0.58, 0.62, 0.4, 0.34])
        inset.step(traj.t[cut], traj.u[cut, 0], where="post", color="#000000", lw=0.7)
        inset.set_title(f"u, raw, t ∈ [{t0:g}, {t0 + _ZOOM:g}] s", fontsize=7)
        inset.tick_params(labelsize=6)
        ax.indicate_inset_zoom(inset, edgecolor="#777777")
    return fig


def sliding_figure(runs):
    """The sliding variable s(t) of (15) along the ISM runs (``runs``: controller name → Trajectory).

    The discontinuous ISM (14) keeps s near zero from t = 0, in a thin chattering band (it switches at
    the Euler step); the continuous ISM (25) lets it move in a boundary layer that grows with τ.
    """
    fig, ax = plotting.new_figure(figsize=(7, 3.2), layout="constrained")
    for name in ("ism", "ism-continuous"):
        traj = runs[name]
        ax.plot(
            plotting.decimate(traj.t),
            plotting.decimate(traj.signals["s"]),
            label=_LABELS[name],
            lw=0.8,
            **_STYLES[name],
        )
    ax.axhline(0.0, color=plotting.CONSTRAINT, lw=0.6)
    ax.set(xlabel="t [s]", ylabel="s [rad/(s·kg·m²)]", title="sliding variable s(t) of (15), G = B̄ᵀ")
    ax.legend(fontsize=8, loc="upper right")
    return fig
