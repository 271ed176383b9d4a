"""Blitting a panel's figure: the kept background plus the data equals a whole draw; limits redraw it."""

import numpy as np

from ccbook.views._blit import Blitter, data_artists
from ccbook.views._canvas import panel_figure


def _pixels(fig):
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def _figure():
    fig = panel_figure((6.0, 3.0))
    ax = fig.subplots()
    ax.grid(True)
    ax.set_title("a title")
    (line,) = ax.plot([0.0, 1.0], [0.2, 0.4])
    ax.set_xlim(-0.5, 1.5)
    ax.set_ylim(-1.0, 1.0)
    return fig, ax, line


def test_the_data_artists_are_what_a_move_changes_not_the_frame():
    fig, ax, line = _figure()
    found = data_artists(ax)
    assert line in found
    assert ax.xaxis not in found and ax.title not in found and ax.patch not in found
    assert not any(spine in found for spine in ax.spines.values())


def test_a_blit_draws_the_same_picture_as_a_whole_draw():
    fig, ax, line = _figure()
    blitter = Blitter(fig)
    assert blitter.draw()  # the first draw is whole
    line.set_data([0.0, 1.0], [-0.5, 0.7])  # the same limits: only the data move
    assert not blitter.draw() and blitter.blits == 1
    blitted = _pixels(fig)
    fig.canvas.draw()
    np.testing.assert_array_equal(blitted, _pixels(fig))  # nothing of the old line is left either


def test_new_limits_or_a_forced_layout_draw_the_figure_whole():
    fig, ax, line = _figure()
    blitter = Blitter(fig)
    blitter.draw()
    ax.set_ylim(-2.0, 2.0)  # new tick labels: the background is out of date
    assert blitter.draw() and blitter.full_draws == 2
    blitted = _pixels(fig)
    fig.canvas.draw()
    np.testing.assert_array_equal(blitted, _pixels(fig))
    assert blitter.draw(force=True) and blitter.full_draws == 3
    ax.set_title("another title")
    assert blitter.draw() and blitter.full_draws == 4
