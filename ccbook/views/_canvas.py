"""The Explore panel's canvas: its size, when it lays out again, its PNG, and where it runs.

The panel (:mod:`ccbook.views._panel`) draws on a figure 840 px wide at most (:func:`panel_figure`), lays
it out again only when its text may need other room (:func:`prepare_draw`), sends the canvas's buffer as
a PNG where no live canvas exists (:func:`png_bytes`), and asks whether it runs in a kernel (where slider
moves are messages from a browser, :func:`in_kernel`, :func:`message_sent`) under ipympl
(:func:`interactive_backend`).
"""

from __future__ import annotations

import io

import matplotlib as mpl

from ccbook.errors import InvalidInput
from ccbook.views.plotting import agg_figure

__all__ = [
    "PANEL_DPI",
    "PANEL_SIZE",
    "PANEL_WIDTH_IN",
    "in_kernel",
    "interactive_backend",
    "message_sent",
    "panel_figure",
    "png_bytes",
    "prepare_draw",
]

PANEL_WIDTH_IN, PANEL_DPI = 8.4, 100
PANEL_SIZE = (PANEL_WIDTH_IN, 3.6)


def panel_figure(figsize=PANEL_SIZE):
    """An Agg figure as the panel draws on: 840 px wide at most, constrained layout (bench, tests)."""
    if figsize[0] > PANEL_WIDTH_IN:
        raise InvalidInput("figsize", figsize, f"must be at most {PANEL_WIDTH_IN} in wide (840 px)")
    return agg_figure(figsize=figsize, dpi=PANEL_DPI, layout="constrained")


def _text_signature(fig) -> tuple:
    """What decides the room the axes' text needs.

    The title and label texts, and for each view limit the length of its short form and its sign (the
    tick labels grow with them).
    """
    sig = []
    for ax in fig.axes:
        sig.append((ax.get_title(), ax.get_xlabel(), ax.get_ylabel()))
        for lo, hi in (ax.get_xlim(), ax.get_ylim()):
            sig.append(tuple((len(f"{abs(v):.2g}"), v < 0) for v in (lo, hi)))
    return tuple(sig)


def prepare_draw(fig, memo: dict) -> bool:
    """Lay the figure out again only when its text may need other room; returns whether it will.

    A constrained layout costs about as much as the rest of a redraw. The panel lays its figure out at
    the first draw and again whenever a title, an axis label or the size or sign of a view limit (so
    the width of the tick labels) changes; otherwise the axes keep their places (``memo`` holds the
    last signature).
    """
    sig = _text_signature(fig)
    again = sig != memo.get("signature")
    memo["signature"] = sig
    fig.set_layout_engine("constrained" if again else "none")
    return again


def interactive_backend() -> bool:
    """Whether matplotlib draws through ipympl (``%matplotlib widget``): the panel's canvas is live."""
    backend = mpl.get_backend().lower()
    return "ipympl" in backend or backend == "widget"


def in_kernel() -> bool:
    """Whether this runs in a Jupyter kernel (where slider moves arrive as messages from a browser)."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return False
    shell = get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def message_sent() -> float | None:
    """When the browser sent the message being handled (its header's date, epoch seconds), if known."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return None
    kernel = getattr(get_ipython(), "kernel", None)
    parent = kernel.get_parent() if kernel is not None and hasattr(kernel, "get_parent") else {}
    date = (parent or {}).get("header", {}).get("date")
    return date.timestamp() if hasattr(date, "timestamp") else None


def png_bytes(fig) -> bytes:
    """The canvas's buffer as PNG bytes (what ``savefig`` would draw, without drawing it again)."""
    import numpy as np
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).save(buf, format="png")
    return buf.getvalue()
