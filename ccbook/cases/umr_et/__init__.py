"""Case ``umr-et`` (chapter 8): unicycle tracking with event-triggered and periodic sampled control.

``_case`` (parameters, the chain of Lemmas 7–9 on the error model, runs), ``_runs`` (the slips and
Table 4's rows), ``_view`` (Figures 42–46 and the Explore drawing), ``_batch`` (the falsification hook).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
