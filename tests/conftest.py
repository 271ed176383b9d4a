"""Shared fixtures: deterministic hypothesis, and a guard against leaked global state."""

import sys
import warnings

import numpy as np
import pytest
from hypothesis import settings

settings.register_profile("ccbook", derandomize=True, database=None, deadline=None, max_examples=60)
settings.load_profile("ccbook")


def _rc_snapshot():
    if "matplotlib" not in sys.modules:
        return None
    import matplotlib as mpl

    return {key: repr(value) for key, value in mpl.rcParams.items()}


@pytest.fixture(autouse=True)
def no_leaked_global_state():
    """Every test leaves rcParams, numpy print options and warning filters as it found them."""
    printoptions = np.get_printoptions()
    filters = list(warnings.filters)
    rc_before = _rc_snapshot()
    yield
    assert np.get_printoptions() == printoptions, "a test changed numpy print options"
    assert list(warnings.filters) == filters, "a test changed the warning filters"
    rc_after = _rc_snapshot()
    if rc_after is not None:
        if rc_before is None:
            import matplotlib as mpl

            rc_before = {key: repr(value) for key, value in mpl.rcParamsOrig.items()}
            rc_before["backend"] = rc_after["backend"]
        changed = sorted(k for k in rc_after if rc_after[k] != rc_before.get(k))
        assert not changed, f"a test changed rcParams: {changed}"


@pytest.fixture
def rng():
    """A seeded generator (tests that draw random numbers take it)."""
    return np.random.default_rng(20261213)


@pytest.fixture
def printed(record_property):
    """``printed(line)``: a figure the test reports (a time, not an assertion), shown after the run.

    The line travels in the test's report (``user_properties``), so it is shown in the terminal summary
    under pytest-xdist too, where a worker's own output is not.
    """

    def report(line: str) -> None:
        record_property("printed", str(line))

    return report


def pytest_terminal_summary(terminalreporter):
    """The lines the tests reported with ``printed``, in the order the tests ran."""
    groups = terminalreporter.stats.values()
    reports = [r for group in groups for r in group if getattr(r, "when", "") == "call"]
    lines = [value for r in reports for key, value in getattr(r, "user_properties", ()) if key == "printed"]
    if lines:
        terminalreporter.section("figures printed by the tests")
        for line in lines:
            terminalreporter.write_line(line)
