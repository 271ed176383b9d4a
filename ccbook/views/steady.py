"""Steady view limits for the Explore panels: round numbers, so a slider step rarely moves them.

The panel lays its figure out again whenever a view limit changes the width of its tick labels
(:func:`ccbook.views.panel.prepare_draw`); autoscaled limits do so at almost every step. Limits taken
from :func:`nice_ceil` change only when the data cross a step of 1, 2, 3, 5 (times a power of ten), and
keep the length of their short form within a decade.
"""

from __future__ import annotations

import math

__all__ = ["nice_ceil", "set_steady"]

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
            return float(round(step * scale, 12))
    return 10.0 * scale


def set_steady(ax, *, x=None, y=None, margin: float = 1.05) -> None:
    """Symmetric limits ±nice_ceil(margin·extent) on the axes given (x, y: the largest |value|)."""
    if x is not None:
        lim = nice_ceil(margin * x)
        ax.set_xlim(-lim, lim)
    if y is not None:
        lim = nice_ceil(margin * y)
        ax.set_ylim(-lim, lim)
