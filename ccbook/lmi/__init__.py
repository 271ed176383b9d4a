"""LMI layer: the ``LmiProgram`` machinery (cvxpy), the shared set conditions and the ``Design`` record.

Also the inscribed ellipsoid of a polytope; every returned point is re-checked with numpy.
"""
