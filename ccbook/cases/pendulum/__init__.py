"""Case ``pendulum`` (chapter 3, section 3.4): ISM + attractive ellipsoids on the perturbed pendulum.

``case`` (parameters, design, runs), ``view`` (Figures 5–13 and the Explore drawing), ``batch`` (the
falsification hook).
"""

from ccbook.cases.pendulum.case import PendulumCase

__all__ = ["PendulumCase"]
