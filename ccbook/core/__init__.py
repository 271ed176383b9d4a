"""Core layer: sets (ellipsoids, polytopes), interval arithmetic, LPV descriptions, compiled affine maps.

numpy and scipy only: nothing here imports cvxpy, matplotlib or ipywidgets (a contract checks it).
"""
