"""The printed form of Lemma 6, (38a) and (38b), kept for reproduction (``form="thesis"``).

Used by :class:`ccbook.methods.interval._feedback.IntervalFeedbackProblem`; the variables are diagonal
(X1 = diag(x1), Q̃_i = diag(q_i), R̃_i = diag(r_i)) and the Parameters those of the workbook form plus
γ. Why the printed pair is not a valid certificate is explained in :mod:`ccbook.methods.interval._feedback`.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook.lmi._program import Lmi, block, diag

__all__ = ["printed_lmis", "corrected_printed_lmis", "stack", "minimum"]


def _last_column(v) -> list:
    """The blocks X1Āᵀ + Y0B̄ᵀ, X1(GA1)ᵀ + Y1B̄ᵀ, X1(GA2)ᵀ + Y2B̄ᵀ, X1 + Y3B̄ᵀ of the last column of (38a)."""
    X1, Bb = diag(v["x1"]), v["Bbar"]
    return [
        X1 @ v["Abar"].T + v["Y0"] @ Bb.T,
        X1 @ v["GA1"].T + v["Y1"] @ Bb.T,
        X1 @ v["GA2"].T + v["Y2"] @ Bb.T,
        X1 + v["Y3"] @ Bb.T,
    ]


def printed_lmis(m: int) -> list[Lmi]:
    """(38a), (38b) as printed, Lemma 6's sign conditions and R̃0 ⪯ μI, for a predictor of size m = 2n."""
    Z = np.zeros((m, m))
    eye = np.eye(m)

    def printed_38a(v):
        X1 = diag(v["x1"])
        col = [*_last_column(v), X1, v["Y3"] @ v["Bbar"].T]
        g = v["gamma"] * eye
        return block(
            [
                [-X1 + diag(v["q0"]), diag(v["r1"]), diag(v["r2"]), Z, Z, Z, col[0]],
                [None, diag(v["q1"]), diag(v["r3"]), Z, Z, Z, col[1]],
                [None, None, diag(v["q2"]), Z, Z, Z, col[2]],
                [None, None, None, -diag(v["r0"]), Z, Z, col[3]],
                [None, None, None, None, -g, Z, col[4]],
                [None, None, None, None, None, -g, col[5]],
                [None, None, None, None, None, None, -X1],
            ]
        )

    def printed_38b(v):
        lhs = v["q0"] + minimum(v["q1"], v["q2"]) + 2 * minimum(v["r1"], v["r2"])
        return v["alpha"] * v["x1"] - lhs

    return [
        Lmi("(38a) printed", printed_38a, strict=False),
        Lmi("(38b) printed", printed_38b, strict=False, elementwise=True),
        Lmi(
            "signs of Lemma 6",
            lambda v: stack(-v["x1"], -v["q0"], v["q1"], v["q2"], -v["r0"], -v["r1"], -v["r2"]),
            elementwise=True,
        ),
        Lmi("R0~ <= mu I", lambda v: v["r0"] - v["mu"], strict=False, elementwise=True),
    ]


def corrected_printed_lmis(m: int) -> list[Lmi]:
    """The printed pair with its two slips mended: (38a) without the γ rows, (38b) split entrywise.

    (38a) keeps the printed block structure (Q̃_i, R̃_i multipliers, X1 = diag(x1)) without the two γ
    rows; (38b) becomes the two inequalities α x1 − q0 − q1 − 2 r1 ≥ 0 and α x1 − q0 − q2 + 2 r2 ≥ 0 the
    sign regions need. The same Parameters as :func:`printed_lmis` (without γ).

    Parameters
    ----------
    m : int
        The plant's size (X1 = diag(x1) is m × m).

    Returns
    -------
    list of Lmi
        (38a) and the two halves of (38b).
    """
    Z = np.zeros((m, m))

    def a38(v):
        X1, c = diag(v["x1"]), _last_column(v)
        return block(
            [
                [-X1 + diag(v["q0"]), diag(v["r1"]), diag(v["r2"]), Z, c[0]],
                [None, diag(v["q1"]), diag(v["r3"]), Z, c[1]],
                [None, None, diag(v["q2"]), Z, c[2]],
                [None, None, None, -diag(v["r0"]), c[3]],
                [None, None, None, None, -X1],
            ]
        )

    def b38(v):
        return stack(
            v["alpha"] * v["x1"] - v["q0"] - v["q1"] - 2 * v["r1"],
            v["alpha"] * v["x1"] - v["q0"] - v["q2"] + 2 * v["r2"],
        )

    return [
        Lmi("(38a) corrected", a38, strict=False),
        Lmi("(38b) corrected", b38, strict=False, elementwise=True),
    ]


def stack(*parts):
    """Flatten and concatenate (numpy or cvxpy) arrays into one vector."""
    if any(isinstance(x, cp.Expression) for x in parts):
        return cp.hstack([cp.vec(x, order="F") for x in parts])
    return np.concatenate([np.asarray(x, dtype=float).reshape(-1, order="F") for x in parts])


def minimum(a, b):
    """Entrywise min{a, b} (concave: a convex constraint when it is bounded below)."""
    return cp.minimum(a, b) if isinstance(a, cp.Expression) else np.minimum(a, b)
