"""Chapter 5: Lemma 7 design, the event-trigger rule (73), Lemmas 8-9 (descriptor method), Algorithm 5.2,
and the exact zero-order-hold check.
"""
