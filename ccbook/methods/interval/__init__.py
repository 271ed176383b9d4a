"""Chapter 4: interval predictor (31)/(35), Lemma 6, safe set (39)-(42), MPC (Problem 1), law (36)."""
