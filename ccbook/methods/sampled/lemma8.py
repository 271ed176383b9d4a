"""Lemma 8: whether the Lemma 7 loop with u = K x(t_k) held for at most h_min is ISS ((72) and (77)).

The problem is compiled once (see :mod:`ccbook.methods.sampled.krasovskii` for the LMI and its
derivation); e^{−2κ1 h_min}, h_min² and 2κ1 R are computed in numpy and fed in as Parameters.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.lmi.program import LmiProgram
from ccbook.lmi.record import Check, Design
from ccbook.methods.sampled.krasovskii import OPTIONS, lemma8_lmis, margin_test
from ccbook.methods.sampled.lemma7 import FORMS
from ccbook.validation import as_matrix, as_positive

__all__ = ["Lemma8Check", "as_vertices"]


def as_vertices(vertices, count: int, n: int) -> np.ndarray:
    """The ``count`` vertex matrices as an array of shape (count, n, n), checked finite."""
    mats = np.asarray(vertices, dtype=float)
    if mats.shape != (count, n, n) or not np.all(np.isfinite(mats)):
        raise InvalidInput("vertices", vertices, f"must have shape ({count}, {n}, {n})")
    return mats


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

    def solve(self, vertices, K, R, *, h_min, kappa1, gamma2, w_max, solver: str = "CLARABEL") -> Design:
        """Check (72) and (77) for a Lemma 7 design.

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
        values = {f"A{j}": mats[j] for j in range(self.count)}
        R = 0.5 * (R + R.T)
        values.update(
            R=R, kR=2 * kappa1 * R, BK=self.B @ K, E=np.exp(-2 * kappa1 * h_min), h2=h_min**2, gamma=gamma2
        )
        params = {"h_min": h_min, "kappa1": kappa1, "gamma2": gamma2}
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
            solve_time=self.program.problem.solver_stats.solve_time or 0.0,
            margins=margins,
            checks=checks,
            params=params,
        )
