"""Every figure of ``python -m ccbook figures all`` can be read: labelled axes, legends where lines are named.

The figures are drawn from short runs (the labels do not depend on the run's length). The cases of a
physical plant (pendulum, robots) give every axis label a unit, except for counts and ratios.
"""

import re

import pytest

from ccbook.cases import case_names, get_case
from ccbook.studies._figures import figure_problems
from ccbook.views.plotting import agg_figure, book_style

PHYSICAL = ("pendulum", "omr", "umr-lemniscate", "umr-sine", "umr-et")
_UNITLESS = re.compile(r"updates|/ limit")  # a count of updates, a command over its limit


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


@pytest.mark.parametrize("name", PHYSICAL)
def test_axes_of_physical_quantities_have_units(name):
    case = get_case(name)
    with book_style():
        figs = case.figures(_short(case))
    bare = {
        (key, label)
        for key, fig in figs.items()
        for ax in fig.axes
        for label in (ax.get_xlabel(), ax.get_ylabel())
        if label and "[" not in label and not _UNITLESS.search(label)
    }
    assert not bare, sorted(bare)
