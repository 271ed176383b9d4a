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
