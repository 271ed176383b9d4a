"""ccbook: an interactive workbook on robust control of systems with input saturation and state
constraints, after the thesis *New Robust Control Strategies for Dynamical Systems with Input
Saturation and State Constraints*.

The package is a set of small modules, imported explicitly (``from ccbook.sets import Ellipsoid``);
importing ``ccbook`` itself loads nothing heavy. Layers, left to right:

errors, validation → sets, intervals → lmi, design modules (sector, ...) → controllers, models,
disturbances → simulate → plotting → cases → widgets → cli.
"""

__version__ = "0.1.0"
