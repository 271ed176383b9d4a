"""A light animation of a mobile robot for the robot notebooks (chapters 6-8).

:func:`robot_animation` returns a matplotlib ``FuncAnimation`` on its own Agg figure (no pyplot, so
nothing is displayed twice in a notebook); a notebook shows it with ``HTML(anim.to_jshtml())``. The
number of frames is fixed by the caller (a few dozen keeps the HTML small and the test run light).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.patches import Circle, Polygon

from ccbook._validation import as_array, as_vector
from ccbook.errors import InvalidInput
from ccbook.views.plotting import CONSTRAINT, SAFE, TRAJECTORY, WARNING, agg_figure

__all__ = ["robot_animation", "body_outline"]

_BODIES = {"unicycle": (0.0, math.pi), "omni": (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)}
_MAX_FRAMES = 500


def body_outline(x: float, y: float, theta: float, *, size: float, body: str = "unicycle") -> dict:
    """The drawn parts of a robot at pose (x, y, θ): wheel rectangles and the heading segment.

    Parameters
    ----------
    x, y, theta : float
        Pose [m, m, rad].
    size : float
        Body radius [m] (drawing units).
    body : {"unicycle", "omni"}
        Two wheels on the axle (at ±90° from the heading) or three wheels at 120° (omnidirectional).

    Returns
    -------
    dict
        ``wheels``: list of (4, 2) corner arrays, one per wheel; ``heading``: (2, 2) segment from the
        centre to the front.
    """
    if body not in _BODIES:
        raise InvalidInput("body", body, f"must be one of {sorted(_BODIES)}")
    half_len, half_wid = 0.45 * size, 0.12 * size
    wheels = []
    for offset in _BODIES[body]:
        # unicycle wheels sit on the axle, rolling along the heading; omni wheels roll tangentially
        a = theta + offset + (math.pi / 2 if body == "unicycle" else 0.0)
        cx, cy = x + size * math.cos(a), y + size * math.sin(a)
        roll = theta if body == "unicycle" else a + math.pi / 2
        ux, uy = math.cos(roll), math.sin(roll)
        nx, ny = -uy, ux
        wheels.append(
            np.array(
                [
                    (
                        cx + sx * half_len * ux + sy * half_wid * nx,
                        cy + sx * half_len * uy + sy * half_wid * ny,
                    )
                    for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1))
                ]
            )
        )
    heading = np.array([[x, y], [x + 1.4 * size * math.cos(theta), y + 1.4 * size * math.sin(theta)]])
    return {"wheels": wheels, "heading": heading}


def _box(box):
    if box is None:
        return None
    vals = [None if v is None else float(v) for v in box]
    if len(vals) != 4:
        raise InvalidInput("box", box, "must be (x_min, x_max, y_min, y_max); None leaves a side open")
    for lo, hi, name in ((vals[0], vals[1], "x"), (vals[2], vals[3], "y")):
        if lo is not None and hi is not None and not lo < hi:
            raise InvalidInput("box", box, f"needs {name}_min < {name}_max")
    return vals


def _limits(points: np.ndarray, box, pad: float) -> tuple:
    lo, hi = points.min(axis=0), points.max(axis=0)
    if box is not None:
        lo = [
            min(lo[0], box[0]) if box[0] is not None else lo[0],
            min(lo[1], box[2]) if box[2] is not None else lo[1],
        ]
        hi = [
            max(hi[0], box[1]) if box[1] is not None else hi[0],
            max(hi[1], box[3]) if box[3] is not None else hi[1],
        ]
    span = max(hi[0] - lo[0], hi[1] - lo[1], 1e-3)
    return (lo[0] - pad * span, hi[0] + pad * span), (lo[1] - pad * span, hi[1] + pad * span), span


def _draw_box(ax, box, xlim, ylim) -> None:
    x0, x1, y0, y1 = box
    style = {"color": CONSTRAINT, "ls": "--", "lw": 1.0}
    for v in (x0, x1):
        if v is not None:
            ax.plot([v, v], [y0 if y0 is not None else ylim[0], y1 if y1 is not None else ylim[1]], **style)
    for v in (y0, y1):
        if v is not None:
            ax.plot([x0 if x0 is not None else xlim[0], x1 if x1 is not None else xlim[1]], [v, v], **style)


def robot_animation(
    t,
    pose,
    *,
    body: str = "unicycle",
    reference=None,
    box=None,
    frames: int = 60,
    figsize=(6, 4),
    interval: int = 100,
    size: float | None = None,
):
    """Animate a robot along a simulated path: body, heading, wheels, reference path, workspace box.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times [s].
    pose : array_like, shape (N, 3)
        Poses (x, y, θ) at ``t``.
    body : {"unicycle", "omni"}
        Two wheels (unicycle) or three at 120° (omnidirectional robot).
    reference : array_like, shape (N, ≥2) or (M, 2), optional
        The reference path (x_d, y_d). With N rows it is taken as sampled at ``t`` and a marker
        follows the reference point.
    box : (x_min, x_max, y_min, y_max), optional
        The workspace box; ``None`` for a side that is not constrained.
    frames : int
        Number of frames, 2 to 500 (sampled evenly from the N samples).
    figsize : (float, float)
        Inches at 100 dpi.
    interval : int
        Milliseconds between frames when played.
    size : float, optional
        Body radius in metres (default 4 % of the scene).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Call ``.to_jshtml()`` for the notebook.
    """
    t = as_vector("t", t)
    pose = as_array("pose", pose, ndim=2)
    if pose.shape != (t.size, 3) or t.size < 2:
        raise InvalidInput("pose", pose.shape, f"must have shape (len(t), 3) = ({t.size}, 3), len(t) ≥ 2")
    if not (isinstance(frames, int | np.integer) and 2 <= frames <= _MAX_FRAMES):
        raise InvalidInput("frames", frames, f"must be an integer from 2 to {_MAX_FRAMES}")
    if body not in _BODIES:
        raise InvalidInput("body", body, f"must be one of {sorted(_BODIES)}")
    ref = None if reference is None else as_array("reference", reference, ndim=2)
    if ref is not None and ref.shape[1] < 2:
        raise InvalidInput("reference", ref.shape, "must have at least 2 columns (x_d, y_d)")
    box = _box(box)
    pts = pose[:, :2] if ref is None else np.vstack([pose[:, :2], ref[:, :2]])
    xlim, ylim, span = _limits(pts, box, 0.06)
    radius = 0.04 * span if size is None else float(size)
    idx = np.unique(np.linspace(0, t.size - 1, int(frames)).round().astype(int))

    fig = agg_figure(figsize=figsize, dpi=100)
    fig.subplots_adjust(left=0.1, right=0.78, bottom=0.12, top=0.96)
    ax = fig.add_subplot()
    ax.set(xlim=xlim, ylim=ylim, xlabel="x [m]", ylabel="y [m]", aspect="equal")
    if box is not None:
        _draw_box(ax, box, xlim, ylim)
    follow = ref is not None and ref.shape[0] == t.size
    if ref is not None:
        ax.plot(ref[:, 0], ref[:, 1], color=CONSTRAINT, ls=":", lw=1.2, label="reference")
    (trail,) = ax.plot([], [], color=SAFE, lw=1.5, label="robot")
    (target,) = ax.plot([], [], "o", color=WARNING, ms=4, label="reference point" if follow else None)
    disk = ax.add_patch(Circle((0, 0), radius, fc="#dddddd", ec=TRAJECTORY, lw=1.0))
    wheels = [ax.add_patch(Polygon(np.zeros((4, 2)), closed=True, fc=TRAJECTORY)) for _ in _BODIES[body]]
    (nose,) = ax.plot([], [], color=WARNING, lw=2.0)
    clock = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)

    def draw(k):
        x, y, th = pose[k]
        parts = body_outline(x, y, th, size=radius, body=body)
        disk.set_center((x, y))
        for patch, corners in zip(wheels, parts["wheels"]):
            patch.set_xy(corners)
        nose.set_data(parts["heading"][:, 0], parts["heading"][:, 1])
        trail.set_data(pose[: k + 1, 0], pose[: k + 1, 1])
        if follow:
            target.set_data([ref[k, 0]], [ref[k, 1]])
        clock.set_text(f"t = {t[k]:.1f} s")
        return [disk, nose, trail, target, clock, *wheels]

    return FuncAnimation(fig, draw, frames=[int(k) for k in idx], interval=int(interval), blit=False)
