"""Case ``omr`` (chapter 6): the chapter-3 design per axis of the omnidirectional robot.

``_params`` (the parameter declarations), ``_case`` (design, runs), ``_hypotheses`` (the hypotheses across
axes), ``_printed`` (the thesis's printed designs judged by the LMIs), ``_view`` (Figures 23–30 and the
Explore drawing), ``_batch`` (the falsification hook) and ``_bench`` (the speed figures of its 70 s run).
The robot, its references and perturbation are kernels of :mod:`ccbook.sim.plants._omr`; the three laws
are one :class:`~ccbook.sim._decoupled.Decoupled` law.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
