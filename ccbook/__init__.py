"""ccbook: an interactive workbook on robust control of systems with input and state constraints.

It follows the thesis *New Robust Control Strategies for Dynamical Systems with Input Saturation and
State Constraints* (A. Gutiérrez Ortega), chapter by chapter.

Architecture
------------
Subpackages are layers; each imports only the layers below it (``lint-imports`` checks this):

============  ======================================================================================
``cli``       the command line, ``python -m ccbook``: ``main``, one module per command group, ``io`` (top)
``teaching``  exercise checkers, the appendix's comparison helpers, the nbgrader course, HTML export
``studies``   falsification, sweeps (grids of designs), every figure with its caption, the benchmark
``cases``     one folder per thesis example: ``case`` (parameters, design, runs), ``view``, ``batch``
``views``     drawing primitives (matplotlib) and the Explore panel (ipywidgets)
``methods``   one folder per thesis chapter: ``saturation`` (ch. 2), ``ism`` (ch. 3), ``interval``
              (ch. 4), ``sampled`` (ch. 5); each holds its LMIs, its design objects and its own law
``thesis``    what the thesis printed: numbers and printed forms of the LMIs, one module per chapter
``sim``       the simulation engine, the plants, generic controllers and disturbances
``lmi``       the LMI machinery (cvxpy), the shared set conditions and the ``Design`` record
``core``      sets, interval arithmetic, LPV descriptions, compiled affine maps (numpy and scipy only)
============  ======================================================================================

``validation``, ``limits`` and ``errors`` sit under everything. The data flow is
model (``sim.plants``) → design (``methods``, solved with ``lmi``) → certificate (``Design.checks``)
→ simulation (``sim._engine``) → picture (``views``) → panel (``views._panel`` via ``cases``).

Public imports
--------------
Everything a notebook needs is importable from the top, lazily (``import ccbook`` loads nothing
heavy; ``from ccbook import Ellipsoid`` loads only ``ccbook.core.sets``)::

    from ccbook import Ellipsoid, Polytope, get_case, explore_case, simulate

The names and where they live are listed once, in the stub ``ccbook/__init__.pyi``, which type checkers
and editors read and which ``lazy_loader.attach_stub`` reads at run time (scikit-image's pattern).
``ccbook.__all__`` lists these names (grouped in the README, "Public imports"); the printed numbers
are also ``from ccbook.thesis import ch3`` (``ch4``, ``ch5``). The modules inside the subpackages are
private (``_name.py``): every public name is importable from its package (``ccbook/<pkg>/__init__.pyi``)
or the top. The README's "Architecture" section is the long form of this docstring.
"""

import lazy_loader as _lazy

__version__ = "0.1.0"

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
