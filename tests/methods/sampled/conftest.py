"""The et-example chain at its defaults, shared by the Lemma 8 and Lemma 9 tests."""

import pytest


@pytest.fixture(scope="module")
def example():
    from ccbook.cases import get_case

    case = get_case("et-example")
    return case, case.parse({}), case.chain(case.parse({}))
