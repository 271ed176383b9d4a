"""A small least-recently-used store: what keeps compiled problems without letting them pile up.

A compiled problem is kept under a key made of the values that shape it (a form, a polytope, the vertices
of an LPV model); the values a re-solve feeds in are cvxpy Parameters and are in no key. A slider that
moves a structural value makes a new key, so every store of compiled problems is bounded: an
:class:`Lru` of ``size`` entries drops the one used longest ago when a new key comes in.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

from ccbook.errors import InvalidInput

__all__ = ["Lru"]

V = TypeVar("V")


class Lru(Generic[V]):
    """At most ``size`` values by key; a new key evicts the least recently used one.

    Parameters
    ----------
    size : int
        The bound (≥ 1).

    Examples
    --------
    >>> kept = Lru(2)
    >>> kept.get("a", lambda: 1), kept.get("b", lambda: 2), kept.get("a", lambda: 0)
    (1, 2, 1)
    >>> kept.get("c", lambda: 3), list(kept)  # "b" was used longest ago: it goes
    (3, ['a', 'c'])
    """

    def __init__(self, size: int):
        if isinstance(size, bool) or not isinstance(size, int) or size < 1:
            raise InvalidInput("size", size, "must be an integer ≥ 1")
        self.size = size
        self._items: OrderedDict[Hashable, V] = OrderedDict()
        self._lock = threading.Lock()  # two threads may ask at once (the chain's lemmas run side by side)

    def get(self, key: Hashable, build: Callable[[], V]) -> V:
        """The value kept under ``key``, or ``build()`` kept under it (the oldest entry then may go)."""
        items = self._items
        with self._lock:
            if key in items:
                items.move_to_end(key)
                return items[key]
        value = build()  # outside the lock: a build may ask this store for something else
        with self._lock:
            value = items.setdefault(key, value)  # a value another thread kept meanwhile wins
        self.put(key, value)
        return value

    def peek(self, key: Hashable, default=None):
        """The value kept under ``key`` (now the most recently used), or ``default``."""
        with self._lock:
            if key not in self._items:
                return default
            self._items.move_to_end(key)
            return self._items[key]

    def put(self, key: Hashable, value: V) -> None:
        """Keep ``value`` under ``key`` (the most recently used; the oldest entry then may go)."""
        with self._lock:
            self._items[key] = value
            self._items.move_to_end(key)
            while len(self._items) > self.size:
                self._items.popitem(last=False)

    def __len__(self) -> int:
        return len(self._items)

    def __contains__(self, key: Hashable) -> bool:
        return key in self._items

    def __iter__(self):
        with self._lock:
            return iter(list(self._items))

    def __getstate__(self):
        return {"size": self.size, "items": list(self._items.items())}  # a lock is not copied

    def __setstate__(self, state):
        self.__init__(state["size"])
        self._items.update(state["items"])

    def clear(self) -> None:
        """Drop every entry."""
        with self._lock:
            self._items.clear()
