"""Chapter 3: integral sliding-mode control with attractive ellipsoids (Lemmas 4-5, Theorem 1, Algorithm 3.1).

``_law`` is the ISM controller (14) and its gain; ``_aem`` the LMIs (23); ``_theorem1`` the design
with the u_max splits.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
