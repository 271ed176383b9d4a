"""Steady view limits for the Explore panels: round numbers, so a slider step rarely moves them.

The panel lays its figure out again whenever a view limit changes the width of its tick labels
(:func:`ccbook.views._canvas.prepare_draw`), and draws it whole, not blitting
(:class:`ccbook.views._blit.Blitter`), whenever a view limit changes at all; autoscaled limits do both at
almost every step. Limits taken from :func:`nice_ceil` change only when the data cross a step of 1, 2,
3, 5 (times a power of ten), and keep the length of their short form within a decade. They hold the
origin (the equilibrium, zero error, zero control), where every panel's phase planes and signals settle.
"""

from __future__ import annotations

import math

__all__ = ["nice_ceil", "set_steady", "set_steady_data", "steady_span"]

_STEPS = (1.0, 2.0, 3.0, 5.0, 10.0)


def nice_ceil(value: float) -> float:
    """The smallest number s·10^k ≥ value with s in (1, 2, 3, 5); 1 for value ≤ 0 or not finite.

    Examples
    --------
    >>> nice_ceil(0.2015), nice_ceil(0.2132), nice_ceil(44.0), nice_ceil(1.0)
    (0.3, 0.3, 50.0, 1.0)
    """
    if not value > 0 or not math.isfinite(value):
        return 1.0
    scale = 10.0 ** math.floor(math.log10(value))
    for step in _STEPS:
        if step * scale >= value * (1 - 1e-12):
            return float(f"{step * scale:.12g}")  # the round number, without the float's last digits
    return 10.0 * scale


def set_steady(ax, *, x=None, y=None, margin: float = 1.05) -> None:
    """Symmetric limits ±nice_ceil(margin·extent) on the axes given (x, y: the largest |value|)."""
    if x is not None:
        lim = nice_ceil(margin * x)
        ax.set_xlim(-lim, lim)
    if y is not None:
        lim = nice_ceil(margin * y)
        ax.set_ylim(-lim, lim)


def steady_span(lo: float, hi: float, margin: float = 1.05) -> tuple[float, float]:
    """Round limits that hold [lo, hi] and 0: each end of the other sign than 0 is ±nice_ceil(margin·|end|).

    Examples
    --------
    >>> steady_span(-0.07, 0.41), steady_span(0.2, 0.9), steady_span(0.0, 0.0)
    ((-0.1, 0.5), (0.0, 1.0), (-1.0, 1.0))
    """
    top = nice_ceil(margin * hi) if hi > 0 else 0.0
    bottom = -nice_ceil(-margin * lo) if lo < 0 else 0.0
    return (-1.0, 1.0) if top == bottom else (bottom, top)


def set_steady_data(ax, *, x: bool = True, y: bool = True, margin: float = 1.05) -> None:
    """Steady limits (:func:`steady_span`) from the data of ``ax`` on the axes given.

    The data are what ``ax.relim()`` finds (lines and patches; collections, such as a control's min–max
    band, are not data to it), as for matplotlib's autoscaling.
    """
    ax.relim()
    (x0, y0), (x1, y1) = ax.dataLim.get_points()
    if x:
        ax.set_xlim(*steady_span(x0, x1, margin))
    if y:
        ax.set_ylim(*steady_span(y0, y1, margin))
