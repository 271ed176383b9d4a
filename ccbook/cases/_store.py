"""The compiled problems a case keeps: one bounded store per instance.

A case compiles a design problem (cvxpy built once, with Parameters) per form and structural setting
and re-solves it when only values move. :meth:`ProblemStore.compiled` keeps what was built under its
key on the instance, the :data:`KEPT` used last (:class:`ccbook.core._lru.Lru`; the least recently used
goes first), so a panel's memory stays bounded however long its sliders move, and two instances share
nothing.
"""

from __future__ import annotations

from ccbook.core._lru import Lru

__all__ = ["KEPT", "ProblemStore"]

KEPT = 4  #: compiled problems (or other objects built) an instance keeps; the least recently used goes first


class ProblemStore:
    """The bounded store of compiled problems (or other objects built) on a case instance."""

    def compiled(self, key: tuple, build, fresh: bool = False):
        """What ``build()`` made for ``key``, kept with the :data:`KEPT` used last (``fresh``: not kept).

        Parameters
        ----------
        key : tuple
            Hashable.
        build : callable
            ``build()`` makes the object.
        fresh : bool

        Returns
        -------
        object
        """
        return build() if fresh else self.__dict__.setdefault("_compiled", Lru(KEPT)).get(key, build)
