"""Chapter 5: event-triggered and periodic sampled control.

Lemma 7's design, the event-trigger rule (73), Lemmas 8-9 (descriptor method), Algorithm 5.2 and the
exact zero-order-hold check.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
