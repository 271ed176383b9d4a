"""Lemma 8: whether the Lemma 7 loop with u = K x(t_k) held for at most h_min is ISS ((72) and (77)).

The LMI (72) (:func:`lemma8_lmis`; its derivation, Φ, in :mod:`ccbook.methods.sampled._krasovskii`) is
compiled once; e^{−2κ1 h_min}, h_min² and 2κ1 R are computed in numpy and fed in as Parameters. Its
search, :meth:`Lemma8Check.largest_hold`, is Algorithm 5.2's bracket search on (72).

Notes
-----
(72) is homogeneous in (R, P2, P3, S1, R1, S12, γ2): ``scaled=True`` solves it at R/λ_max(R) and
γ2/λ_max(R), which only conditions the numbers (a small ℰ(R), as the robot's, has a large R); (77) is
judged with the true γ2.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook._validation import as_matrix, as_positive
from ccbook.errors import InvalidInput
from ccbook.lmi._program import Lmi, LmiProgram, block, he
from ccbook.lmi._record import Check, Design
from ccbook.methods.sampled._algorithm52 import largest_feasible
from ccbook.methods.sampled._krasovskii import OPTIONS, margin_test
from ccbook.methods.sampled._lemma7 import FORMS

__all__ = ["Lemma8Check", "as_vertices", "lemma8_lmis"]


def as_vertices(vertices, count: int, n: int) -> np.ndarray:
    """The ``count`` vertex matrices as an array of shape (count, n, n), checked finite."""
    mats = np.asarray(vertices, dtype=float)
    if mats.shape != (count, n, n) or not np.all(np.isfinite(mats)):
        raise InvalidInput("vertices", vertices, f"must have shape ({count}, {n}, {n})")
    return mats


def _zeros(r: int, c: int) -> np.ndarray:
    return np.zeros((r, c))


def lemma8_lmis(B, D, count: int, *, form: str) -> list[Lmi]:
    """The LMIs of Lemma 8 ((72) as printed, or the derivation above) for K and R given.

    Names used: variables P2, P3, S1, R1, S12; parameters A{j} (j < count), R, kR = 2κ1 R, BK, E, h2, gamma.
    """
    n, q = D.shape

    def valid(j):
        def build(v):
            A, P2, P3, R1, S12, E = v[f"A{j}"], v["P2"], v["P3"], v["R1"], v["S12"], v["E"]
            return block(
                [
                    [v["kR"] + v["S1"] - E * R1 + he(P2.T @ A), v["R"] - P2.T + A.T @ P3,
                     E * (R1 - S12) + P2.T @ v["BK"], E * S12, P2.T @ D],
                    [None, -he(P3) + v["h2"] * R1, P3.T @ v["BK"], _zeros(n, n), P3.T @ D],
                    [None, None, -E * (2 * R1 - he(S12)), E * (R1 - S12), _zeros(n, q)],
                    [None, None, None, -E * (v["S1"] + R1), _zeros(n, q)],
                    [None, None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    def printed(j):
        def build(v):
            A, P2, P3, R1, E = v[f"A{j}"], v["P2"], v["P3"], v["R1"], v["E"]
            return block(
                [
                    [he(P2 @ A) + v["S1"] + 2 * E * R1, v["R"] - P2.T + P3 @ A,
                     E * R1 + P2.T @ v["BK"], P2.T @ D],
                    [None, -2 * P3.T + v["h2"] * R1, P3.T @ v["BK"], P3.T @ D],
                    [None, None, -E * (R1 + v["S1"]), _zeros(n, q)],
                    [None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    tag = "" if count == 1 else "[{}]"
    if form == "thesis":
        lmis = [Lmi("(72)" + tag.format(j), printed(j), strict=True) for j in range(count)]
        lmis += [Lmi(f"{k} ≻ 0", lambda v, k=k: v[k], positive=True) for k in ("P2", "P3", "R1", "S1")]
        return lmis
    lmis = [Lmi("(72)" + tag.format(j), valid(j), strict=True) for j in range(count)]
    lmis += [
        Lmi("S1 ≻ 0", lambda v: v["S1"], positive=True),
        Lmi("[R1, S12; ⋆, R1] ⪰ 0", lambda v: block([[v["R1"], v["S12"]], [None, v["R1"]]]), positive=True),
    ]
    return lmis


class Lemma8Check:
    """Lemma 8's LMI (72) for K and R of Lemma 7: whether the loop with u = K x(t_k) held ≤ h_min is ISS.

    Parameters
    ----------
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
    vertices : int
        Number N of matrices the LMI is imposed at: the vertices A0 + A_j, or one, A0 + A_max I.
    form : {"valid", "thesis"}
    """

    name = "Lemma 8"

    def __init__(self, B, D, vertices: int, *, form: str = "valid"):
        if form not in FORMS:
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.B = as_matrix("B", B)
        n = self.B.shape[0]
        self.D = as_matrix("D", D, (n, None))
        self.form = form
        self.count = int(vertices)
        sym = form == "thesis"
        var = {
            "P2": cp.Variable((n, n), symmetric=sym, name="P2"),
            "P3": cp.Variable((n, n), symmetric=sym, name="P3"),
            "S1": cp.Variable((n, n), symmetric=True, name="S1"),
            "R1": cp.Variable((n, n), symmetric=True, name="R1"),
        }
        if not sym:
            var["S12"] = cp.Variable((n, n), name="S12")
        par = {f"A{j}": cp.Parameter((n, n), name=f"A{j}") for j in range(self.count)}
        par.update(
            R=cp.Parameter((n, n), symmetric=True, name="R"),
            kR=cp.Parameter((n, n), symmetric=True, name="2 kappa1 R"),
            BK=cp.Parameter((n, n), name="BK"),
            E=cp.Parameter(pos=True, name="exp(-2 kappa1 h_min)"),
            h2=cp.Parameter(pos=True, name="h_min^2"),
            gamma=cp.Parameter(pos=True, name="gamma2"),
        )
        lmis = lemma8_lmis(self.B, self.D, self.count, form=form)
        self.program = LmiProgram(self.name, var, par, lmis=lmis, maximize_margin=True, options=OPTIONS)

    def solve(
        self, vertices, K, R, *, h_min, kappa1, gamma2, w_max, solver: str = "CLARABEL", scaled: bool = False
    ) -> Design:
        """Check (72) and (77) for a Lemma 7 design.

        ``scaled`` solves (72) at R/λ_max(R), γ2/λ_max(R) (module notes; ``params`` then records
        ``scale``).

        Parameters
        ----------
        vertices : array_like, shape (N, n, n)
            The matrices (72) is imposed at (as Lemma 7's).
        K : array_like, shape (p, n)
        R : array_like, shape (n, n)
            Lemma 7's gain and ellipsoid.
        kappa1, gamma2 : float
            κ1 and γ2 of (72) and (77).
        w_max : float
            |w| ≤ w_max.
        h_min : float
            The hold [s].
        solver : str
            The cvxpy solver.
        scaled : bool
            Solve at the scaled R (module notes).

        Returns
        -------
        Design
            Checks ``(72)`` (value: the margin t, which must be positive) and ``(77)`` (value:
            γ2 w_max²/(2κ1) ≤ 1); ``certified`` when both pass. A check, so it does not raise when
            (72) fails: the record says so.
        """
        n = self.B.shape[0]
        mats = as_vertices(vertices, self.count, n)
        K = as_matrix("K", K, (self.B.shape[1], n))
        R = as_matrix("R", R, (n, n))
        h_min, kappa1 = as_positive("h_min", h_min), as_positive("kappa1", kappa1)
        gamma2, w_max = as_positive("gamma2", gamma2), as_positive("w_max", w_max)
        scale = _scale(R) if scaled else 1.0
        values = {f"A{j}": mats[j] for j in range(self.count)}
        R = R / scale
        R = 0.5 * (R + R.T)
        BK, E = self.B @ K, np.exp(-2 * kappa1 * h_min)
        values.update(R=R, kR=2 * kappa1 * R, BK=BK, E=E, h2=h_min**2, gamma=gamma2 / scale)
        params = {"h_min": h_min, "kappa1": kappa1, "gamma2": gamma2} | ({"scale": scale} if scaled else {})
        t, sol = margin_test(self.program, values, solver)
        found = sol is not None
        margins = dict(sol.margins) if found else {}
        ratio = gamma2 * w_max**2 / (2 * kappa1)
        checks = {
            "(72)": Check("(72)", found, t, "(72) holds with a margin t > 0 (value: t)"),
            "(77)": Check("(77)", ratio <= 1.0, ratio, "γ2 w_max² / (2κ1) ≤ 1: ℰ(R̃_c) ⊂ ℰ(R)"),
        }
        keys = [k for k in ("P2", "P3", "S1", "R1", "S12") if sol is not None and k in sol.values]
        return Design(
            name=self.name,
            form=self.form,
            matrices={k: sol.values[k] for k in keys},
            scalars={"t": t},
            solver=solver,
            status=sol.status if sol is not None else "infeasible",
            solve_time=getattr(self.program.problem.solver_stats, "solve_time", None) or 0.0,
            margins=margins,
            checks=checks,
            params=params,
        )

    def largest_hold(  # noqa: PLR0913 (public keyword API)
        self, vertices, K, R, *, h_lo, h_hi, kappa1, gamma2, w_max, tol, scaled=False, solver="CLARABEL"
    ) -> tuple[float, int]:
        """The largest hold h ∈ [h_lo, h_hi] for which (72) holds with K and R: ``(h, solves)``.

        Algorithm 5.2's bracket search (:func:`ccbook.methods.sampled._algorithm52.largest_feasible`) on
        (72); a hold h_min is covered by Lemma 8 exactly when h_min ≤ this bound.

        Parameters
        ----------
        vertices : array_like, shape (N, n, n)
            The matrices (72) is imposed at (as Lemma 7's).
        K : array_like, shape (p, n)
        R : array_like, shape (n, n)
            Lemma 7's gain and ellipsoid.
        kappa1, gamma2 : float
            κ1 and γ2 of (72) and (77).
        w_max : float
            |w| ≤ w_max.
        h_lo, h_hi : float
            The search interval [s].
        tol : float
            The bracket's final width [s].
        scaled : bool
            Solve at the scaled R.
        solver : str
            The cvxpy solver.

        Returns
        -------
        (float, int)
            The largest hold and the number of solves.

        Raises
        ------
        InfeasibleDesign
            Naming Lemma 8 when (72) fails already at ``h_lo``.
        """

        def test(h):
            out = self.solve(
                vertices, K, R, h_min=h, kappa1=kappa1, gamma2=gamma2, w_max=w_max, scaled=scaled
            )
            return out.scalars["t"], (out if out.checks["(72)"].passed else None)

        h, _, tests = largest_feasible(test, h_lo, h_hi, tol=tol, name=self.name)
        return h, tests


def _scale(R: np.ndarray) -> float:
    """λ_max(R), the scale of ``scaled=True`` (module notes); ``InvalidInput`` unless R ≻ 0."""
    w = np.linalg.eigvalsh(R)
    if not w[0] > 0:
        raise InvalidInput("R", R, "must be positive definite")
    return float(w[-1])
