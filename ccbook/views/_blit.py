"""Redrawing a panel's figure by blitting: the axes' frames as a kept background, the data drawn on it.

Most of a panel redraw is not the data: the tick labels, axis labels and titles (text laid out and
rendered glyph by glyph) cost two thirds of an Agg draw of the pendulum's panel, and a slider move
rarely changes them. :class:`Blitter` draws the figure once without its data artists, keeps that
picture (``copy_from_bbox``), and on the next redraw restores it and draws only the data artists on it,
in their z-order. It draws the whole figure again whenever what the background shows may have changed:
a new layout, an axes' view limits, position, scale, labels or title, the canvas size, or a 3-D axes.

The data artists of an axes are its children except its axis objects, spines, background patch and
titles: lines, patches, collections, images, texts and the legend. They are drawn on top of the axes'
grid and frame; a full draw puts the grid (z-order 1.5) above patches of z-order 1, so where a grid line
crosses a filled patch the blitted picture differs by that line's pixels. The panel's static picture
(``savefig``) is always a full draw.
"""

from __future__ import annotations

from operator import attrgetter

from matplotlib.axis import Axis
from matplotlib.spines import Spine

__all__ = ["Blitter", "data_artists"]


def data_artists(ax) -> list:
    """The artists of ``ax`` that a slider moves or may move, in drawing order (z-order, then order)."""
    frame = {id(ax.patch), id(ax.title), id(ax._left_title), id(ax._right_title)}
    keep = [
        a
        for a in ax.get_children()
        if not isinstance(a, Axis | Spine) and id(a) not in frame and a.get_visible()
    ]
    return sorted(keep, key=attrgetter("zorder"))


def _background_key(fig) -> tuple:
    """What the background shows besides the data: when it changes, the figure is drawn whole."""
    key = [fig.canvas.get_width_height(), fig.dpi]
    texts = (getattr(fig, name, None) for name in ("_suptitle", "_supxlabel", "_supylabel"))
    key.append(tuple(t.get_text() if t is not None else None for t in texts))
    for ax in fig.axes:
        key.append(
            (
                ax.name,
                ax.get_visible(),
                tuple(ax.get_position().bounds),
                tuple(ax.viewLim.bounds),
                ax.get_xscale(),
                ax.get_yscale(),
                ax.get_title(),
                ax.get_xlabel(),
                ax.get_ylabel(),
            )
        )
    return tuple(key)


class Blitter:
    """Draws a figure on its Agg canvas (or an ipympl canvas, which is one), blitting when it can.

    Attributes
    ----------
    full_draws, blits : int
        How many redraws drew the whole figure, and how many only its data on the kept background.
    """

    def __init__(self, fig):
        self.fig = fig
        self._background = None
        self._key = None
        self.full_draws = 0
        self.blits = 0

    def _axes(self):
        return [ax for ax in self.fig.axes if ax.get_visible()]

    def draw(self, force: bool = False) -> bool:
        """Redraw the figure into its canvas's buffer; returns whether it was drawn whole.

        ``force`` draws it whole (a new layout). Nothing is sent anywhere: the caller shows the buffer.
        """
        fig = self.fig
        ax_all = self._axes()
        fig.canvas.get_renderer()  # the renderer of the current size (a resize makes a new one)
        key = _background_key(fig)
        whole = force or self._background is None or key != self._key or any(ax.name == "3d" for ax in ax_all)
        if whole:
            self._draw_background(ax_all)
            self.full_draws += 1
        else:
            fig.canvas.restore_region(self._background)
            self.blits += 1
        renderer = fig.canvas.get_renderer()
        for ax in ax_all:
            for artist in data_artists(ax):
                artist.draw(renderer)
        self._key = _background_key(fig)  # the draw may have set limits or a layout
        return whole

    def _draw_background(self, ax_all) -> None:
        """Draw the figure without its data artists and keep that picture."""
        fig = self.fig
        hidden = [a for ax in ax_all for a in data_artists(ax) if not a.get_animated()]
        for artist in hidden:
            artist.set_animated(True)  # the axes skip animated artists when they draw
        try:
            renderer = fig.canvas.get_renderer()
            renderer.clear()
            fig.draw(renderer)
        finally:
            for artist in hidden:
                artist.set_animated(False)
        self._background = fig.canvas.copy_from_bbox(fig.bbox)
