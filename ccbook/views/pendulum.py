"""Figures and the Explore panel of the ``pendulum`` case (counterparts of Figures 5–13)."""

from __future__ import annotations

import numpy as np

from ccbook.core.sets import Ellipsoid
from ccbook.views import plotting

__all__ = ["PendulumViews"]

_GREEN, _RED = "#b7e1a1", "#f4a6a6"
_LABELS = {"ism": "ISM", "ism-continuous": "ISM_c", "linear": "u = Kz"}
_STYLES = {
    "ism": {"color": plotting.SAFE},
    "ism-continuous": {"color": plotting.ATTRACTIVE, "ls": "--"},
    "linear": {"color": "#9467bd", "ls": ":"},
}


def _sets(design, params):
    """ℰ(R) and ℰ(P_r) (P_r = P / r²) of a design."""
    r = params["r"] if params["r"] != 0 else 1.0
    return Ellipsoid(design.matrices["R"]), Ellipsoid(design.matrices["P"] / r**2)


class PendulumViews:
    """Mixin of :class:`ccbook.cases.pendulum.PendulumCase`: drawing only."""

    def explore_compute(self, params):
        """Design and the run of the selected controller."""
        design = self.design(params)
        traj = self.run(design, params, controller=params["controller"])
        return {"design": design, "traj": traj, "params": dict(params)}

    def explore_summary(self, params) -> str:
        """The feasibility map over (u_max, w̄) (7 × 7 over the sliders' ranges), the setting starred."""
        u_grid, w_grid = (np.linspace(*self.param(k).slider[:2], 7) for k in ("u_max", "w_bar"))
        grid = self.feasibility_map(params, u_grid, w_grid)
        j = int(np.argmin(np.abs(u_grid - params["u_max"])))
        i = int(np.argmin(np.abs(w_grid - params["w_bar"])))
        head = "".join(f"<th>{u:g}</th>" for u in u_grid)
        rows = []
        for k in range(w_grid.size - 1, -1, -1):
            cells = "".join(
                f"<td style='background:{_GREEN if grid[k, m] else _RED};width:2.2em;text-align:center'>"
                f"{'★' if (k, m) == (i, j) else ''}</td>"
                for m in range(u_grid.size)
            )
            rows.append(f"<tr><th>{w_grid[k]:g}</th>{cells}</tr>")
        return (
            "<div style='font-size:85%'>Designs exist (green) over w̄ (rows) × u_max (columns); "
            f"★ nearest to the current setting.<table><tr><th>w̄ \\ u_max</th>{head}</tr>{''.join(rows)}"
            "</table></div>"
        )

    def explore_figure(self, fig, params):
        """The x1–x2 shadow with the sets, the regulation error, and the controls."""
        axes = fig.subplots(1, 3)
        ax_p, ax_e, ax_u = axes
        box = self.polytope(params)
        plotting.plot_polytope(ax_p, box, coords=(0, 1))
        ax_p.set_title("ℰ(R_p), ℰ(P_r,p), box")
        ax_e.axhline(0.0, color="k", lw=0.6)
        ax_e.set_xlabel("t [s]")
        ax_e.set_title("e_y = r − x1")
        ax_u.set_title("u (blue), σ(u0), u_I")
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

    def explore_render(self, artists, result) -> str:
        """Update the drawing in place; returns the status text."""
        ax_p, ax_e, ax_u = artists["axes"]
        design, traj, params = result["design"], result["traj"], result["params"]
        safe, attractive = _sets(design, params)
        artists["R"] = plotting.plot_ellipsoid(ax_p, safe, (0, 1), artists=artists["R"])
        artists["Pr"] = plotting.plot_ellipsoid(
            ax_p, attractive, (0, 1), artists=artists["Pr"], color=plotting.ATTRACTIVE
        )
        artists["path"] = plotting.plot_phase(
            ax_p, traj, (0, 1), polytope=artists["box"], artists=artists["path"], lw=1
        )
        t, err = plotting.decimate(traj.t), plotting.decimate(params["r"] - traj.x[:, 0])
        if artists["err"] is None:
            (artists["err"],) = ax_e.plot(t, err, color=plotting.SAFE)
        artists["err"].set_data(t, err)
        artists["u"] = plotting.plot_control(
            ax_u, traj.t, traj.u[:, 0], u_max=params["u_max"], artists=artists["u"]
        )
        for key, signal, color in (("u0", "u_0", plotting.ATTRACTIVE), ("uI", "u_I", "#9467bd")):
            artists[key] = plotting.plot_control(
                ax_u, traj.t, traj.signals[signal], artists=artists[key], label=signal, color=color, lw=0.8
            )
        for ax in (ax_p, ax_e):
            ax.relim()
            ax.autoscale_view()
        top = 1.1 * max(
            params["u_max"], float(np.max(np.abs(traj.u))), float(np.max(np.abs(traj.signals["u_I"])))
        )
        ax_u.set_xlim(traj.t[0], traj.t[-1])
        ax_u.set_ylim(-top, top)
        ax_u.set_ylabel("")
        s = design.scalars
        z0_level = design.checks["x0_in_safe_set"].value
        K = design.matrices["K"][0]
        return (
            f"{design.form} form: K = ({', '.join(f'{k:.2f}' for k in K)}), u_Imax = {s['u_Imax']:.3f}, "
            f"u0max = {s['u0max']:.3f}, z(0)ᵀRz(0) = {z0_level:.3f}"
            + ("" if design.certified else "; NOT certified: " + ", ".join(design.failures()))
        )

    def figures(self, params=None):
        """Counterparts of Figures 5–13 (valid form) for the three controllers."""
        params = self.parse(params)
        design = self.design(params)
        runs = {name: self.run(design, params, controller=name) for name in self.controllers}
        box = self.polytope(params)
        out = {}
        for number, i, label in ((5, 0, "x1"), (6, 1, "x2"), (7, 2, "xr")):
            fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
            for name, traj in runs.items():
                plotting.plot_state(ax, traj, i, polytope=box, label=_LABELS[name], **_STYLES[name])
            if i == 0:
                ax.axhline(params["r"], color="k", lw=0.6, label="r")
            ax.legend(fontsize=8)
            out[f"fig{number:02d}_{label}"] = fig
        fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
        for name, traj in runs.items():
            ax.plot(traj.t, params["r"] - traj.x[:, 0], label=_LABELS[name], **_STYLES[name])
        ax.set_xlabel("t [s]")
        ax.set_ylabel("e_y")
        ax.legend(fontsize=8)
        out["fig08_error"] = fig
        for number, name in ((9, "ism"), (10, "ism-continuous"), (11, "linear")):
            fig, ax = plotting.new_figure(figsize=(7, 3.5), layout="constrained")
            traj = runs[name]
            plotting.plot_control(ax, traj.t, traj.u[:, 0], u_max=params["u_max"], label="u")
            if name != "linear":
                plotting.plot_control(
                    ax, traj.t, traj.signals["u_0"], label="σ(u0)", color=plotting.ATTRACTIVE, lw=0.8
                )
                plotting.plot_control(ax, traj.t, traj.signals["u_I"], label="u_I", color="#9467bd", lw=0.8)
                ax.set_ylabel("u, σ(u0), u_I")
            ax.set_title(f"controls, {_LABELS[name]}")
            ax.legend(fontsize=8)
            out[f"fig{number:02d}_controls_{name.replace('-', '_')}"] = fig
        out["fig12_3d"] = self._fig12(design, params, runs)
        out["fig13_projection"] = self._fig13(design, params, runs, box=box)
        return out

    def _fig12(self, design, params, runs):
        safe, attractive = _sets(design, params)
        fig = plotting.agg_figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
        plotting.plot_ellipsoid3d(ax, safe)
        plotting.plot_ellipsoid3d(ax, attractive, color=plotting.ATTRACTIVE, alpha=0.3)
        for name, traj in runs.items():
            ax.plot(traj.x[:, 0], traj.x[:, 1], traj.x[:, 2], label=_LABELS[name], **_STYLES[name])
        ax.set_xlabel("x1")
        ax.set_ylabel("x2")
        ax.set_zlabel("x_r")
        ax.legend(fontsize=8)
        return fig

    def _fig13(self, design, params, runs, *, box):
        safe, attractive = _sets(design, params)
        fig, ax = plotting.new_figure(figsize=(6, 5), layout="constrained")
        plotting.plot_polytope(ax, box, coords=(0, 1))
        plotting.plot_ellipsoid(ax, safe, (0, 1), label="ℰ(R_p)")
        plotting.plot_ellipsoid(ax, attractive, (0, 1), color=plotting.ATTRACTIVE, label="ℰ(P_r,p)")
        for name, traj in runs.items():
            plotting.plot_phase(ax, traj, (0, 1), polytope=box, label=_LABELS[name], **_STYLES[name])
        ax.legend(fontsize=8)
        return fig
