"""Named, documented parameter sets for the thesis's examples.

A case bundles one example: its parameters (with defaults, meaning and admissible range), its
design, its closed-loop simulations, its figures and the compute/render pair behind its Explore
panel. Notebooks, the command line, the benchmark and the tests all use the same case objects.

A case is a folder, ``cases/<name>/``: ``_case.py`` (the case class: parameters, design, runs),
``_view.py`` (its figures and Explore drawing), ``_batch.py`` (its falsification hook) and, where they
fit, modules of one idea each (``omr/_printed.py``: the thesis's printed designs judged by the LMIs).
``_base`` holds the protocol's entry points (parse once, check the design, call the hook) over three
parts: ``_declarations`` (a case's class attributes and the checks against them), ``_store`` (the
compiled problems an instance keeps) and ``_hook_defaults`` (the hooks and their defaults); ``_param``
is the parameter declaration, ``_setting`` the parsed values, ``_hooks`` what the falsification hooks
share.

``from_matrices(method, A=..., B=..., ...)`` (:mod:`ccbook.cases.custom`) makes a chapter 2, 3 or 5
case of a plant of your own (not registered: the command line knows the thesis's cases only).

``get_case(name)`` returns a fresh instance; a case keeps its compiled design problems on the
instance (the few used last, :data:`ccbook.cases._base.KEPT`), so re-solving with new slider values does
not rebuild them, and two instances share nothing.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
