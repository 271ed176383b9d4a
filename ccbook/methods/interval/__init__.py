"""Chapter 4: interval predictor (31)/(35), Lemma 6, safe set (39)-(42), MPC (Problem 1), law (36)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
