"""Methods layer, one subpackage or module per thesis chapter.

``_saturation`` (ch. 2: Lemma 3 and the saturated linear design), ``ism`` (ch. 3: integral sliding mode and
attractive ellipsoids), ``interval`` (ch. 4: interval predictor, Lemma 6, MPC), ``sampled`` (ch. 5:
Lemmas 7-9, the event trigger and the sampling-period search).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
