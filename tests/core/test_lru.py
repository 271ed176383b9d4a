"""The least-recently-used store that bounds every store of compiled problems."""

import pickle

import pytest

from ccbook.core._lru import Lru
from ccbook.errors import InvalidInput


def test_a_key_is_built_once_and_kept():
    kept, built = Lru(3), []
    for key in ("a", "b", "a", "a", "b"):
        kept.get(key, lambda key=key: built.append(key) or key.upper())
    assert built == ["a", "b"] and list(kept) == ["a", "b"]
    assert kept.get("a", lambda: "never") == "A"


def test_the_least_recently_used_goes_first_not_the_oldest():
    kept = Lru(3)
    for key in "abc":
        kept.get(key, lambda key=key: key)
    kept.get("a", lambda: "never")  # "a" is now the most recent: "b" is the least recently used
    kept.get("d", lambda: "d")
    assert list(kept) == ["c", "a", "d"] and "b" not in kept
    assert kept.peek("c") == "c"  # peek counts as a use
    kept.put("e", "e")
    assert list(kept) == ["d", "c", "e"]


def test_the_bound_holds_for_any_number_of_keys():
    kept, built = Lru(4), []
    for i in range(1000):
        kept.get(i % 37, lambda i=i: built.append(i) or i)
        assert len(kept) <= 4
    assert len(kept) == 4 and list(kept) == [34, 35, 36, 0]  # the last four asked for
    assert len(built) == 1000  # 37 keys in turn through 4 places: every request is a miss


def test_peek_and_put():
    kept = Lru(2)
    assert kept.peek("x") is None and kept.peek("x", 0.5) == 0.5 and len(kept) == 0
    kept.put("x", 1.0)
    kept.put("x", 2.0)  # a key put again is replaced, not added
    assert len(kept) == 1 and kept.peek("x") == 2.0
    kept.put("y", 3.0)
    kept.put("z", 4.0)
    assert list(kept) == ["y", "z"]
    kept.clear()
    assert len(kept) == 0


@pytest.mark.parametrize("size", [0, -1, 2.5, True, "3"])
def test_a_size_that_is_not_a_positive_integer_is_refused(size):
    with pytest.raises(InvalidInput) as info:
        Lru(size)
    assert info.value.argument == "size"


def test_a_copy_through_pickle_keeps_the_entries_and_the_order():
    kept = Lru(3)
    for key in "abc":
        kept.put(key, key * 2)
    kept.peek("a")
    back = pickle.loads(pickle.dumps(kept))
    assert back.size == 3 and list(back) == ["b", "c", "a"] and back.peek("b") == "bb"
    back.put("d", "dd")
    assert list(back) == ["a", "b", "d"]
