"""The public names of ``ccbook.teaching.exercises``, for lazy_loader and type checkers."""

from . import ch02, ch03, ch04, ch05, ch06, ch07, ch08, own_plant
from ._feedback import NOT_ATTEMPTED, Feedback, number_in, vector_of

__all__ = [
    "Feedback",
    "NOT_ATTEMPTED",
    "ch02",
    "ch03",
    "ch04",
    "ch05",
    "ch06",
    "ch07",
    "ch08",
    "number_in",
    "own_plant",
    "vector_of",
]
