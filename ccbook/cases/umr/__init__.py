"""Cases ``umr-lemniscate`` and ``umr-sine`` (chapter 7): unicycle tracking with the unit-vector ISM.

``params`` (the parameter declarations of both), ``case`` (one class for both references: Theorem 4,
runs), ``view`` (Figures 33–41 and the Explore drawing), ``batch`` (the falsification hook).
"""

from ccbook.cases.umr.case import ExtremeSlip, UmrCase, UmrLemniscate, UmrSine, run_table

__all__ = ["UmrCase", "UmrLemniscate", "UmrSine", "ExtremeSlip", "run_table"]
