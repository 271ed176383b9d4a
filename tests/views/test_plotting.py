"""Plots: breaches drawn in the warning colour, in-place updates, and no global style change."""

import matplotlib as mpl
import numpy as np
import pytest

from ccbook import plotting
from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.sim._engine import Trajectory


def _traj(x, u=None):
    t = np.linspace(0, 1, len(x))
    u = np.zeros((len(x), 1)) if u is None else np.asarray(u, float).reshape(-1, 1)
    return Trajectory(t, np.asarray(x, float), u, np.zeros((len(x), 0)), t[:-1])


def test_state_breaches_are_drawn_in_the_warning_colour():
    x = np.column_stack([np.linspace(0, 2, 21), np.zeros(21)])  # crosses x1 = 1 half-way
    traj = _traj(x)
    box = Polytope.box([1.0, 1.0])
    fig, ax = plotting.new_figure()
    art = plotting.plot_state(ax, traj, 0, polytope=box)
    t_b = np.asarray(art["breach"].get_xdata(), float)
    y_b = np.asarray(art["breach"].get_ydata(), float)
    assert art["breach"].get_color() == plotting.WARNING
    assert set(np.round(traj.t[x[:, 0] > 1], 12)) <= set(np.round(t_b[~np.isnan(t_b)], 12))
    assert np.all(y_b[~np.isnan(y_b)] >= 0.9 - 1e-12)  # only the breach and its neighbours
    assert sorted(line.get_ydata()[0] for line in art["bounds"]) == [-1.0, 1.0]
    inside = plotting.plot_state(ax, _traj(x * 0.4), 0, polytope=box)
    assert np.all(np.isnan(np.asarray(inside["breach"].get_ydata(), float)))


def test_a_single_broken_sample_in_a_long_run_is_still_drawn():
    x = np.zeros((10001, 2))
    x[7000, 1] = 1.5  # one sample outside |x2| <= 1
    art = plotting.plot_phase(plotting.new_figure()[1], _traj(x), polytope=Polytope.box([1.0, 1.0]))
    assert np.nanmax(np.asarray(art["breach"].get_ydata(), float)) == 1.5
    assert len(art["line"].get_xdata()) <= 2002  # the main line is decimated


def test_envelope_keeps_the_band_of_a_chattering_signal():
    t = np.linspace(0, 10, 10001)
    y = np.where(np.arange(t.size) % 2, 4.0, -4.0) + np.sin(t)  # bang-bang on a slow mean
    tb, lo, hi, mean = plotting.envelope(t, y, max_points=500)
    assert tb.size <= 500 and np.all(lo <= mean) and np.all(mean <= hi)
    assert lo.min() == y.min() and hi.max() == y.max()
    # the mean is the equivalent signal, up to one unpaired ±4 sample in a bin of 21: 4/21 < 0.2
    np.testing.assert_allclose(mean, np.sin(tb), atol=0.25)


def test_phase_and_control_update_in_place():
    box = Polytope.box([1.0, 1.0])
    fig, ax = plotting.new_figure()
    art = plotting.plot_phase(ax, _traj(np.zeros((5, 2))), polytope=box)
    n_lines = len(ax.lines)
    x = np.column_stack([np.linspace(0, 1.5, 5), np.zeros(5)])
    again = plotting.plot_phase(ax, _traj(x), polytope=box, artists=art)
    assert again is art and len(ax.lines) == n_lines
    np.testing.assert_allclose(art["line"].get_xdata(), x[:, 0])
    assert np.count_nonzero(~np.isnan(np.asarray(art["breach"].get_xdata(), float))) >= 1
    u = np.array([0.0, 0.5, 1.5, 0.5, 0.0])
    cu = plotting.plot_control(ax, np.arange(5.0), u, u_max=1.0)
    over = np.asarray(cu["breach"].get_ydata(), float)
    assert over[2] == 1.5 and np.isnan(over[0])
    plotting.plot_control(ax, np.arange(5.0), u * 0, u_max=2.0, artists=cu)
    assert cu["band"][0].get_ydata()[0] == 2.0
    assert np.all(np.isnan(np.asarray(cu["breach"].get_ydata(), float)))


def test_sets_are_drawn_where_they_are():
    fig, ax = plotting.new_figure()
    E = Ellipsoid(np.diag([1.0, 4.0, 9.0]))
    line = plotting.plot_ellipsoid(ax, E, coords=(0, 2))
    np.testing.assert_allclose(np.max(line.get_xdata()), 1.0, rtol=1e-3)
    np.testing.assert_allclose(np.max(line.get_ydata()), 1 / 3, rtol=1e-3)
    patch = plotting.plot_polytope(ax, Polytope.box([1.0, 2.0, 3.0]), coords=(1, 2))
    assert np.max(patch.get_xy()[:, 1]) == pytest.approx(3.0)
    fig3 = plotting.agg_figure()
    ax3 = fig3.add_subplot(projection="3d")
    plotting.plot_ellipsoid3d(ax3, E)
    fig3.canvas.draw()


def test_book_style_restores_rcparams():
    before = dict(mpl.rcParams)
    with plotting.book_style():
        assert mpl.rcParams["axes.grid"] is True
    assert dict(mpl.rcParams) == before
