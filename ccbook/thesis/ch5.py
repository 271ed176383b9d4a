"""What chapter 5 printed: the numbers of section 5.4 and two printed-form LMIs, read as printed.

The numbers (Lemma 7's R, P, K; Lemma 9's K2, P1, P2 and h̄; the threshold ε of (74)) are plain
read-only data. The builders evaluate printed forms at the printed numbers:
:func:`lemma7_reading_eig` measures how far a reading of the printed Lemma 7 LMI is from holding, and
:func:`printed_79_margin` the best margin of the printed (79) at the printed P1, P2. Both re-check the
returned point with numpy.

Examples
--------
>>> from ccbook.thesis import ch5
>>> float(ch5.LEMMA7["R"][0, 0]), ch5.LEMMA9["h_bar"]
(0.2502, 0.2)
"""

from __future__ import annotations

import math
from types import MappingProxyType

import cvxpy as cp
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.limits import bisection_budget
from ccbook.lmi._program import Lmi, LmiProgram, block, he

__all__ = [
    "VERTICES",
    "LEMMA7",
    "LEMMA9",
    "THRESHOLD",
    "lemma7_reading_eig",
    "printed_79_margin",
    "algorithm_5_2_as_printed",
]


def _frozen(rows) -> np.ndarray:
    arr = np.array(rows, dtype=float)
    arr.setflags(write=False)
    return arr


#: The vertex matrices A_j printed in section 5.4 (box |x1| < 2, |x2| < 1), shape (2, 2) each.
VERTICES = tuple(
    _frozen(m) for m in ([[0, 2], [2, 0]], [[0, 2], [-2, 0]], [[0, -2], [2, 0]], [[0, -2], [-2, 0]])
)

#: Lemma 7 as printed: ℰ(R), the switching set ℰ(P) (printed P = 2R), the gain K, and the data
#: w_max, γ and δ it was solved with.
LEMMA7 = MappingProxyType(
    {
        "R": _frozen([[0.2502, 0.0152], [0.0152, 1.2304]]),
        "P": _frozen([[0.5004, 0.0304], [0.0304, 2.4607]]),
        "K": _frozen([[-0.1394, -1.2693]]),
        "w_max": 0.4,
        "gamma": 0.2,
        "delta": 0.4486,
        "h_min": 0.1,
    }
)

#: Lemma 9 and Algorithm 5.2 as printed: the gain K2, P1 and P2 of (79) and the period h̄.
LEMMA9 = MappingProxyType(
    {
        "K2": _frozen([[-2.5322, -3.8710]]),
        "P1": _frozen([[5.3448, -0.0281], [-0.0281, 3.8928]]),
        "P2": _frozen([[3.8978, 0.5874], [0.5874, 3.4911]]),
        "h_bar": 0.2,
    }
)

#: The threshold of (74) as printed: ε = 0.0592 and R_s = 16.891 I (= I/ε).
THRESHOLD = MappingProxyType({"epsilon": 0.0592, "R_s": 16.891})


def lemma7_reading_eig(vertex_systems, B, D, *, x1_d: bool, he_x1a: bool, q_w: float) -> float:
    """Smallest λ_max over Z of one reading of the printed Lemma 7 LMI at the printed R, K, δ, γ.

    Readings: the (1,3) block X1·D (``x1_d``) or D; He{X1 A} (``he_x1a``) or He{A X1}; the (3,3) block
    −γ q_w. Z is free subject to [X1, Zᵀ; Z, u_max²] ⪰ 0 (u_max = 2). Minimises t with every vertex's
    matrix ⪯ tI and returns the largest eigenvalue over the vertices, re-checked with numpy at the
    solver's Z: negative means the printed numbers satisfy this reading.

    Parameters
    ----------
    vertex_systems : array_like, shape (N, n, n)
        A0 + A_j at every vertex.
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
    x1_d, he_x1a : bool
        The reading of the (1,3) block and of the He term.
    q_w : float
        The factor of −γ in the (3,3) block.

    Returns
    -------
    float
        The largest eigenvalue at the best Z (negative: the printed numbers satisfy this reading).
    """
    R, K, delta, gamma = LEMMA7["R"], LEMMA7["K"], LEMMA7["delta"], LEMMA7["gamma"]
    X1 = np.linalg.inv(R)
    Y, M = K @ X1, gamma * X1 @ LEMMA7["P"] @ X1

    def matrix(A, Z):
        AX = X1 @ A + A.T @ X1 if he_x1a else A @ X1 + X1 @ A.T
        d13 = X1 @ D if x1_d else D
        zero = np.zeros((1, D.shape[1]))
        return block(
            [
                [AX + he(B @ Y) + M, B * delta - Y.T + Z.T, d13],
                [None, -2 * delta, zero],
                [None, None, -gamma * q_w],
            ]
        )

    def shifted(A):
        return lambda v: matrix(A, v["Z"]) - v["t"] * np.eye(X1.shape[0] + 1 + D.shape[1])

    lmis = [Lmi(f"vertex {j} ⪯ tI", shifted(A), strict=False) for j, A in enumerate(vertex_systems)]
    lmis.append(Lmi("Z bound", lambda v: block([[X1, v["Z"].T], [None, 4.0]]), strict=False, positive=True))
    var = {"Z": cp.Variable((1, X1.shape[0])), "t": cp.Variable()}
    sol = LmiProgram("printed Lemma 7", var, {}, lmis=lmis, objective=lambda v: -v["t"]).solve(
        {}, require=False
    )
    Z = sol.values["Z"]
    return max(float(np.linalg.eigvalsh(matrix(A, Z))[-1]) for A in vertex_systems)


def printed_79_margin(Y, A, *, B, D, kappa2: float, h: float = 0.2, eps_d: float = 0.5) -> float:
    """Best re-checked margin of the printed (79) at the printed P1, P2, over R1 ≻ 0, S ≻ 0 and γ3 ≤ 10³.

    ``Y`` is the reading of the gain (K2 P2 or K2 P2⁻¹), ``A`` the matrix (79) is imposed at. Positive
    means the printed numbers fit (79) as printed.

    Parameters
    ----------
    Y : array_like, shape (p, n)
        The gain term, as read.
    A : array_like, shape (n, n)
        The matrix (79) is imposed at.
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
    kappa2 : float
        κ2 of (79).
    h : float
        The period [s] in e^{−2κ2 h}.
    eps_d : float
        The disturbance weight.

    Returns
    -------
    float
        The margin, re-checked with numpy (positive: (79) holds as printed).
    """
    P1, P2 = LEMMA9["P1"], LEMMA9["P2"]
    E = math.exp(-2 * kappa2 * h)
    q = D.shape[1]

    def lmi79(v):
        return block(
            [
                [
                    he(A @ P2) + 2 * kappa2 * v["S"] - E * v["R1"],
                    P1 - P2 + eps_d * A @ P2,
                    E * v["R1"] + B @ Y,
                    D,
                ],
                [None, -2 * eps_d * P2 + h * h * v["R1"], eps_d * B @ Y, eps_d * D],
                [None, None, -E * (v["R1"] + v["S"]), np.zeros((A.shape[0], q))],
                [None, None, None, -v["g3"] * np.eye(q)],
            ]
        )

    n = A.shape[0]
    var = {
        "R1": cp.Variable((n, n), symmetric=True),
        "S": cp.Variable((n, n), symmetric=True),
        "g3": cp.Variable(),
    }
    lmis = [
        Lmi("(79)", lmi79),
        Lmi("R1 ≻ 0", lambda v: v["R1"], positive=True),
        Lmi("S ≻ 0", lambda v: v["S"], positive=True),
        Lmi("γ3 ≤ 1e3", lambda v: v["g3"] - 1e3, strict=False, elementwise=True),
    ]
    sol = LmiProgram("printed (79)", var, {}, lmis=lmis, maximize_margin=True).solve({}, require=False)
    return -max(m.max_eig for m in sol.margins.values() if m.strict)


def algorithm_5_2_as_printed(test, h_lo: float, h_hi: float, *, tol: float) -> float:
    """Algorithm 5.2 with its branches as printed: a feasible midpoint lowers the upper end.

    ``test(h) -> (t, found)`` as for :func:`ccbook.methods.sampled._algorithm52.largest_feasible`. The
    loop stops when the bracket is shorter than ``tol`` (the printed test never ends); it halves the
    bracket each time, so it runs at most log2((h_hi − h_lo)/tol) + 1 times. Returns the last midpoint,
    which walks to h_hi or to h_lo instead of to the boundary of feasibility.
    """
    if not (h_hi > h_lo and tol > 0):
        raise InvalidInput("tol", tol, f"needs tol > 0 and h_hi > h_lo (got [{h_lo:g}, {h_hi:g}])")
    halvings = bisection_budget(h_lo, h_hi, tol)  # refused before any test above MAX_BISECTION
    h_b = 0.5 * (h_lo + h_hi)
    for _ in range(halvings + 1):
        if not h_hi - h_lo > tol:
            break
        h_b = 0.5 * (h_lo + h_hi)
        if test(h_b)[1] is not None:
            h_hi = h_b
        else:
            h_lo = h_b
    return h_b
