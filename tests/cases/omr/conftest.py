"""The fixtures of the omr tests: the case and its default (certified) design."""

import pytest

from ccbook.cases import get_case


@pytest.fixture(scope="module")
def case():
    return get_case("omr")


@pytest.fixture(scope="module")
def design(case):
    return case.design(case.parse())
