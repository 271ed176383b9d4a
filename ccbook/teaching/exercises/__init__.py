"""Exercise checkers of the chapter notebooks, one module per chapter (``ch02``, ``ch03``, ...).

A checker takes the student's answer and the setting as arguments (never a notebook's globals), tests a
*property* of the answer (a threshold is a threshold if a design exists just above it and not just
below), enforces the range the exercise states, and returns a :class:`Feedback` that prints a specific
message. ``feedback.require()`` prints it and raises ``AssertionError`` when the answer fails, which is
how nbgrader's autograder cells award the points.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
