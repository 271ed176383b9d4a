"""Teaching with the workbook: exercises, the appendix, the course and the static pages.

- :mod:`~ccbook.teaching.exercises`: the exercise checkers, one module per chapter notebook;
- :mod:`~ccbook.teaching._appendix`: the comparison helpers of the appendix notebook (thesis vs workbook);
- :mod:`~ccbook.teaching._course`: nbgrader, the course folder and autograding (``python -m ccbook course``);
- :mod:`~ccbook.teaching._export`: every notebook executed as static HTML (``python -m ccbook html``).

The wing sits above ``studies`` and under ``cli``; its four modules are independent of each other.
Nothing is imported here, so importing one of them loads only what it needs.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
