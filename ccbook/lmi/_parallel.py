"""Two independent LMI solves at once: one on a worker thread, one on the caller's.

Clarabel releases the GIL while it solves, so two solves of *different* compiled problems (never two of
the same: a cvxpy Problem holds its Parameter values) overlap on two cores. The results are those of
the two calls made one after the other: nothing is shared between them. The worker is joined before
:func:`beside` returns, also when a call raises (its exception is re-raised here).

Notes
-----
:meth:`ccbook.lmi._program.LmiProgram.solve` silences cvxpy's "Solution may be inaccurate" warning in a
``warnings.catch_warnings`` block, which saves and restores the process-wide filter list and so is not
thread-safe: two such blocks overlapping on two threads can leave a filter behind. :func:`beside` wraps
both calls in one outer block (installing the same filter), which restores the caller's filters
whatever order the inner blocks end in.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

__all__ = ["beside"]

T = TypeVar("T")
U = TypeVar("U")


def beside(side: Callable[[], T], main: Callable[[], U]) -> tuple[T, U]:
    """``(side(), main())``, with ``side`` run on one worker thread while ``main`` runs on this one.

    Examples
    --------
    >>> beside(lambda: 1 + 1, lambda: "main")
    (2, 'main')
    """
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Solution may be inaccurate", category=UserWarning)
        with ThreadPoolExecutor(max_workers=1) as pool:
            job = pool.submit(side)
            try:
                here = main()
            finally:
                there = job.exception()  # waits: the worker ends before we return or raise
            if there is not None:
                raise there
            return job.result(), here
