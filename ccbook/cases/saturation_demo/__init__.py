"""Case ``saturation-demo`` (chapter 2): the largest invariant ellipsoid under input saturation.

``case`` (parameters, design, runs, figures and the Explore drawing), ``batch`` (the falsification hook).
"""

from ccbook.cases.saturation_demo.case import A, B, SaturationDemo

__all__ = ["SaturationDemo", "A", "B"]
