"""Case ``omr`` (chapter 6): the chapter-3 design per axis of the omnidirectional robot.

``params`` (the parameter declarations), ``case`` (design, runs), ``hypotheses`` (the hypotheses across
axes), ``printed`` (the thesis's printed designs judged by the LMIs), ``view`` (Figures 23–30 and the
Explore drawing), ``batch`` (the falsification hook) and ``bench`` (the speed figures of its 70 s run).
The robot, its references and perturbation are kernels of :mod:`ccbook.sim.plants.omr`; the three laws
are one :class:`~ccbook.sim.decoupled.Decoupled` law.
"""

from ccbook.cases.omr.case import OmrCase

__all__ = ["OmrCase"]
