"""Exercise checkers of the chapter notebooks, one module per chapter (``ch02``, ``ch03``, ...).

A checker takes the student's answer and the setting as arguments (never a notebook's globals), tests a
*property* of the answer (a threshold is a threshold if a design exists just above it and not just
below), enforces the range the exercise states, and returns a :class:`Feedback` that prints a specific
message. ``feedback.require()`` prints it and raises ``AssertionError`` when the answer fails, which is
how nbgrader's autograder cells award the points.
"""

from ccbook.teaching.exercises.feedback import NOT_ATTEMPTED, Feedback, number_in, vector_of

__all__ = ["Feedback", "NOT_ATTEMPTED", "number_in", "vector_of"]
