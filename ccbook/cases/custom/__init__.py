"""Your own plant: the chapter 2, 3 and 5 cases with plant data the thesis does not have.

``_matrices`` (:func:`from_matrices`), ``_case`` (the case classes it makes), ``_batch`` (their
falsification hooks).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
