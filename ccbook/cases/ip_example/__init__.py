"""Case ``ip-example`` (chapter 4, section 4.4): interval predictor + MPC switched control.

``params`` (the parameter declarations), ``case`` (design, runs), ``view`` (Figures 15–18 and the
Explore drawing), ``recheck`` (the Explore panel's first stage: the previous design judged at a new
setting), ``batch`` (the falsification hook in the coordinates of the certificate).
"""

from ccbook.cases.ip_example.case import HANDOVER_STEPS, IpExample, inclusion_violations

__all__ = ["IpExample", "inclusion_violations", "HANDOVER_STEPS"]
