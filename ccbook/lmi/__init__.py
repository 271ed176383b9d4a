"""LMI layer: the ``LmiProgram`` machinery (cvxpy), the shared set conditions, the inscribed ellipsoid
and the frozen ``Design`` record with its numpy re-checks.
"""
