"""Your own plant: the chapter 2, 3 and 5 cases with plant data the thesis does not have.

``matrices`` (:func:`from_matrices`), ``case`` (the case classes it makes), ``batch`` (their
falsification hooks).
"""

from ccbook.cases.custom.matrices import METHODS, from_matrices

__all__ = ["from_matrices", "METHODS"]
