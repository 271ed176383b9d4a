"""Studies of a case: what the workbook asks of a design beyond one solve.

- :mod:`~ccbook.studies.falsification`: the falsification harness (``falsify``: vectorised worst-case
  runs against a certified set, with an RK4 reference; ``harness``, ``runner``, ``scenarios``);
- :mod:`~ccbook.studies._sweeps`: a grid of designs over two parameters on any executor (``sweep``);
- :mod:`~ccbook.studies._figures`: every figure of a chapter with its thesis caption;
- :mod:`~ccbook.studies._bench`: the speed figures (``python -m ccbook bench``);
- :mod:`~ccbook.studies._feasibility`: the one search over a case's settings (a design here, over a grid,
  the largest or smallest value with one) that the exercises, the sweeps and the notebooks call.

The wing sits above ``cases`` and under ``teaching`` and ``cli``. Nothing is imported here, so importing
one study loads only what it needs.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
