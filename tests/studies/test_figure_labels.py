"""Every figure of ``python -m ccbook figures all`` can be read: labelled axes, legends where lines are named.

The figures are drawn from short runs (the labels do not depend on the run's length).
"""

import pytest

from ccbook.cases import case_names, get_case
from ccbook.studies.figures import figure_problems
from ccbook.views.plotting import agg_figure, book_style


def _short(case) -> dict:
    return {"t_final": 2.0} if "t_final" in case.parse({}) else {}


def test_the_check_can_fail():
    fig = agg_figure()
    ax = fig.subplots()
    ax.plot([0, 1], label="a")
    ax.plot([1, 0], label="b")
    assert figure_problems(fig) == [
        "axes 0: no x label",
        "axes 0: no y label",
        "2 labelled lines in one axes and no legend",
    ]
    ax.set(xlabel="t [s]", ylabel="x [m]")
    ax.legend()
    assert figure_problems(fig) == []


@pytest.mark.parametrize("name", case_names())
def test_every_figure_has_labelled_axes_and_legends(name):
    case = get_case(name)
    with book_style():
        figs = case.figures(_short(case))
    bad = {key: figure_problems(fig) for key, fig in figs.items()}
    assert not any(bad.values()), {k: v for k, v in bad.items() if v}
