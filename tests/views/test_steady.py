"""Steady view limits: round, holding the data and the origin; a slider's steps rarely move them."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ccbook.cases import explore_case
from ccbook.views._steady import nice_ceil, steady_span

finite = st.floats(-1e6, 1e6, allow_nan=False)


@given(finite, finite)
def test_a_steady_span_holds_the_data_and_zero_with_round_ends(a, b):
    lo, hi = min(a, b), max(a, b)
    bottom, top = steady_span(lo, hi)
    assert bottom <= min(lo, 0.0) and top >= max(hi, 0.0) and bottom < top
    for end in (bottom, top):
        assert end == 0.0 or abs(end) == nice_ceil(abs(end))  # 1, 2, 3 or 5 times a power of ten


# the browser test's moves (tests/test_browser.py): the panels whose slider moved a view limit at
# almost every step while they were autoscaled
MOVES = {
    "saturation-demo": ("u_max", [round(1.05 + 0.05 * k, 6) for k in range(10)]),
    "pendulum": ("u_max", [round(5.5 + 0.1 * k, 6) for k in range(10)]),
    "et-example": ("u_max", [round(1.9 + 0.1 * k, 6) for k in range(10)]),
    "omr": ("v_max", [round(2.5 + 0.1 * k, 6) for k in range(10)]),
}


@pytest.mark.parametrize("case", list(MOVES))
def test_slider_steps_mostly_blit_and_the_view_holds_every_line(case):
    slider, values = MOVES[case]
    panel = explore_case(case, coalesce=False)
    before = panel.blitter.full_draws
    for value in values:
        panel.controls[slider].value = value
        assert panel.error is None, (case, value, panel.error)
        for ax in panel.fig.axes:
            (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
            for line in ax.get_lines():
                xy = np.asarray(line.get_xydata(), float)
                xy = xy[np.all(np.isfinite(xy), axis=1)]
                if xy.size and line.get_transform() == ax.transData:  # not axhline's axes coordinates
                    assert x0 <= xy[:, 0].min() and xy[:, 0].max() <= x1, (case, value, ax.get_title())
                    assert y0 <= xy[:, 1].min() and xy[:, 1].max() <= y1, (case, value, ax.get_title())
    whole = panel.blitter.full_draws - before
    assert whole <= 3, f"{case}: {whole} of {len(values)} moves drew the figure whole"
