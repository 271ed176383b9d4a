"""Methods layer, one subpackage or module per thesis chapter.

``saturation`` (ch. 2: Lemma 3 and the saturated linear design), ``ism`` (ch. 3: integral sliding mode and
attractive ellipsoids), ``interval`` (ch. 4: interval predictor, Lemma 6, MPC), ``sampled`` (ch. 5:
Lemmas 7-9, the event trigger and the sampling-period search).
"""
