"""Case ``et-example`` (chapter 5, section 5.4): event-triggered and periodic sampled control.

``case`` (parameters, the chain of Lemmas 7–9, runs), ``view`` (Figures 20–22 and the Explore drawing),
``batch`` (the falsification hook).
"""

from ccbook.cases.et_example.case import EtExample

__all__ = ["EtExample"]
