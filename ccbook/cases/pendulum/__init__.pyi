"""The public names of ``ccbook.cases.pendulum``, for lazy_loader and type checkers."""

from ._case import PendulumCase

__all__ = [
    "PendulumCase",
]
