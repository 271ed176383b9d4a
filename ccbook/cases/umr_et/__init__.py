"""Case ``umr-et`` (chapter 8): unicycle tracking with event-triggered and periodic sampled control.

``case`` (parameters, the chain of Lemmas 7–9 on the error model, runs), ``runs`` (the slips and
Table 4's rows), ``view`` (Figures 42–46 and the Explore drawing), ``batch`` (the falsification hook).
"""

from ccbook.cases.umr_et.case import Slips, UmrEt, tracking_table

__all__ = ["UmrEt", "Slips", "tracking_table"]
