"""Chapter 3: integral sliding-mode control with attractive ellipsoids (Lemmas 4-5, Theorem 1, Algorithm 3.1).

``law`` is the ISM controller (14) and its gain; ``aem`` the LMIs (23); ``theorem1`` the design
with the u_max splits.
"""
