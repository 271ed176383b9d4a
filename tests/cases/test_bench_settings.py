"""The benchmark's table: a valid slider setting pair and targets for every case, kept out of the cases."""

import pytest

from ccbook.cases import CASES, case_names, get_case
from ccbook.cases._base import Case
from ccbook.cases._bench_settings import BENCH, BenchSettings, bench_of


@pytest.mark.parametrize("name", case_names())
def test_every_case_has_settings_that_parse_and_differ(name):
    bench = bench_of(name)
    assert bench is BENCH[name] and len(bench.settings) == 2 and bench.targets["cycle_ms"] > 0
    case = get_case(name)
    first, second = (case.parse(s) for s in bench.settings)
    assert first != second  # the slider cycle moves something
    assert bench.extra is None or callable(bench.extra)


def test_no_case_holds_benchmark_data():
    assert sorted(BENCH) == sorted(case_names())
    for cls in (Case, *CASES.values()):
        assert not [n for n in vars(cls) if n.startswith("bench")], cls.__name__


def test_a_case_not_listed_is_measured_at_its_defaults():
    assert bench_of("custom-ism") == BenchSettings() and BenchSettings().settings == ({},)
