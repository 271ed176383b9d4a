"""Chapter 5: event-triggered and periodic sampled control.

Lemma 7's design, the event-trigger rule (73), Lemmas 8-9 (descriptor method), Algorithm 5.2 and the
exact zero-order-hold check.
"""
