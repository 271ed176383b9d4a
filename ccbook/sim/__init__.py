"""Simulation layer: the closed-loop engine, the plant catalogue, generic controllers and disturbances.

Plain floats and numpy; no cvxpy, no plotting.
"""
