"""What the thesis printed: numbers (matrices, gains, bounds) and printed forms of its LMIs.

The one home of printed material. Methods and cases import it; it imports neither.
"""
