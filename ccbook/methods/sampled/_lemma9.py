"""The certified sampling period of chapter 5: Lemma 9 with Algorithm 5.2 (h̄, K2 and ℰ(P_c)).

The LMIs Ψ ⪯ 0 and (80) (:func:`lemma9_lmis`; their derivation in
:mod:`ccbook.methods.sampled._krasovskii`) are compiled once; the non-linear maps of the slider values
(e^{−2κh}, h², εA_j, 2κR, 2κ2/(γ3 w_max²)) are computed in numpy and fed in as Parameters, so the search
over h̄ (Algorithm 5.2, :mod:`ccbook.methods.sampled._algorithm52`) only re-solves.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from ccbook._validation import as_bound, as_matrix, as_positive, as_spd
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._program import Lmi, LmiProgram, block, he
from ccbook.lmi._record import Check, Design
from ccbook.methods.sampled._algorithm52 import grid_boundary, largest_feasible
from ccbook.methods.sampled._krasovskii import OPTIONS, margin_test
from ccbook.methods.sampled._lemma7 import FORMS
from ccbook.methods.sampled._lemma8 import as_vertices

__all__ = ["Lemma9Problem", "Lemma9Design", "lemma9_lmis"]


def lemma9_lmis(B, D, count: int, *, form: str, input_bound: bool = True) -> list[Lmi]:
    """The LMIs of Lemma 9 and (80): the derivation above, or (79) as printed.

    Names used: variables X (P2 of the thesis), Pb (P1), S, R1, S12, Y; parameters A{j}, eA{j} = εA_j,
    E, h2, eps, k2 = 2κ2, gamma, c80, X2, u2 (and, for the thesis form, the printed c80).
    """
    n, p = B.shape
    q = D.shape[1]
    zn, zq = np.zeros((n, n)), np.zeros((n, q))

    def valid(j):
        def build(v):
            A, X, Pb, R1, S12, E, Y = v[f"A{j}"], v["X"], v["Pb"], v["R1"], v["S12"], v["E"], v["Y"]
            return block(
                [
                    [he(A @ X) + v["k2"] * Pb + v["S"] - E * R1, Pb - X + X.T @ v[f"eA{j}"].T,
                     E * (R1 - S12) + B @ Y, E * S12, D],
                    [None, -v["eps"] * he(X) + v["h2"] * R1, v["eps"] * (B @ Y), zn, v["eps"] * D],
                    [None, None, -E * (2 * R1 - he(S12)), E * (R1 - S12), zq],
                    [None, None, None, -E * (v["S"] + R1), zq],
                    [None, None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    def printed(j):
        def build(v):
            A, X, R1, E, Y = v[f"A{j}"], v["X"], v["R1"], v["E"], v["Y"]
            return block(
                [
                    [he(A @ X) + v["k2"] * v["S"] - E * R1, v["Pb"] - X + v[f"eA{j}"] @ X, E * R1 + B @ Y, D],
                    [None, -2 * v["eps"] * X + v["h2"] * R1, v["eps"] * (B @ Y), v["eps"] * D],
                    [None, None, -E * (R1 + v["S"]), zq],
                    [None, None, None, -v["gamma"] * np.eye(q)],
                ]
            )  # fmt: skip

        return build

    tag = "" if count == 1 else "[{}]"
    schur80 = Lmi("(80)", lambda v: block([[v["c80"] * v["Pb"], v["X"].T], [None, v["X2"]]]), positive=True)
    if form == "thesis":
        lmis = [Lmi("(79)" + tag.format(j), printed(j), strict=True) for j in range(count)] + [schur80]
        lmis += [Lmi(f"{k} ≻ 0", lambda v, k=k: v[k], positive=True) for k in ("X", "Pb", "R1", "S")]
        return lmis
    lmis = [Lmi("(79)" + tag.format(j), valid(j), strict=True) for j in range(count)]
    lmis += [
        schur80,
        Lmi("P1 ≻ 0", lambda v: v["Pb"], positive=True),
        Lmi("S ≻ 0", lambda v: v["S"], positive=True),
        Lmi("[R1, S12; ⋆, R1] ⪰ 0", lambda v: block([[v["R1"], v["S12"]], [None, v["R1"]]]), positive=True),
    ]
    if input_bound:
        lmis += [
            Lmi(
                f"input bound[{i}]",
                lambda v, i=i: block([[he(v["X"]) - v["X2"], v["Y"][i : i + 1, :].T], [None, v["u2"][i]]]),
                positive=True,
            )
            for i in range(p)
        ]
    return lmis


class Lemma9Problem:
    """Lemma 9 and (80) compiled once, and Algorithm 5.2: the largest certified period h̄ and its K2.

    Deprecated alias: ``Lemma9Design``, this class's old name, stays importable for one release.

    Parameters
    ----------
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
    vertices : int
        Number N of matrices the LMI is imposed at: the vertices A0 + A_j of the region where û is
        used (e.g. the box around ℰ(P)), or one, A0 + A_max I (the thesis's shift).
    form : {"valid", "thesis"}
    input_bound : bool
        Valid form: also require |K2 x| ≤ u_max on ℰ(P), where (78) is used without saturation.

    Notes
    -----
    The returned ``P1`` and ``P2`` are the design variables P̄ and X of
    :mod:`ccbook.methods.sampled._krasovskii` (the thesis's names in (79)); in the valid form P2 is a
    general (non-symmetric) invertible matrix.
    """

    name = "Lemma 9"

    def __init__(self, B, D, vertices: int, *, form: str = "valid", input_bound: bool = True):
        if form not in FORMS:
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.B = as_matrix("B", B)
        n, p = self.B.shape
        self.D = as_matrix("D", D, (n, None))
        self.form = form
        self.count = int(vertices)
        self.input_bound = input_bound and form == "valid"
        sym = form == "thesis"
        var = {
            "X": cp.Variable((n, n), symmetric=sym, name="P2"),
            "Pb": cp.Variable((n, n), symmetric=True, name="P1"),
            "S": cp.Variable((n, n), symmetric=True, name="S"),
            "R1": cp.Variable((n, n), symmetric=True, name="R1"),
            "Y": cp.Variable((p, n), name="Y"),
        }
        if not sym:
            var["S12"] = cp.Variable((n, n), name="S12")
        par = {}
        for j in range(self.count):
            par[f"A{j}"] = cp.Parameter((n, n), name=f"A{j}")
            par[f"eA{j}"] = cp.Parameter((n, n), name=f"eps A{j}")
        par.update(
            E=cp.Parameter(pos=True, name="exp(-2 kappa2 h)"),
            h2=cp.Parameter(pos=True, name="h^2"),
            eps=cp.Parameter(pos=True, name="epsilon"),
            k2=cp.Parameter(pos=True, name="2 kappa2"),
            gamma=cp.Parameter(pos=True, name="gamma3"),
            c80=cp.Parameter(pos=True, name="P_c scale"),
            X2=cp.Parameter((n, n), symmetric=True, name="X2"),
        )
        if self.input_bound:
            par["u2"] = cp.Parameter(p, pos=True, name="u_max^2")
        self.lmis = lemma9_lmis(self.B, self.D, self.count, form=form, input_bound=self.input_bound)
        self.program = LmiProgram(self.name, var, par, lmis=self.lmis, maximize_margin=True, options=OPTIONS)

    def pc_scale(self, kappa2: float, gamma3: float, w_max: float) -> float:
        """P_c = scale · P2⁻ᵀ P1 P2⁻¹: 2κ2/(γ3 w_max²) (derivation) or 2κ2 γ3² w_max² (as printed).

        Parameters
        ----------
        kappa2, gamma3 : float
            κ2 and γ3.
        w_max : float
            |w| ≤ w_max.

        Returns
        -------
        float
        """
        if self.form == "thesis":
            return 2 * kappa2 * gamma3**2 * w_max**2
        return 2 * kappa2 / (gamma3 * w_max**2)

    def values(self, vertices, X2, kappa2, *, gamma3, epsilon, w_max, u_max=None) -> dict:
        """The Parameter values of every h-independent quantity (checked).

        Parameters
        ----------
        vertices : array_like, shape (N, n, n)
            The matrices (79)–(80) are imposed at.
        X2 : array_like, shape (n, n)
            Lemma 7's X2: Lemma 9 works inside ℰ(X2⁻¹).
        kappa2, gamma3, epsilon : float
            κ2, γ3 and ε of (79)–(80).
        w_max : float
            |w| ≤ w_max.
        u_max : float or array_like, shape (p,), optional
            The bound |K2 x| ≤ u_max on ℰ(P), when the problem was built with an input bound.

        Returns
        -------
        dict
            Parameter name → value.
        """
        n, p = self.B.shape
        mats = as_vertices(vertices, self.count, n)
        X2 = as_spd("X2", X2)
        if X2.shape != (n, n):
            raise InvalidInput("X2", X2, f"must have shape ({n}, {n})")
        kappa2, gamma3 = as_positive("kappa2", kappa2), as_positive("gamma3", gamma3)
        epsilon, w_max = as_positive("epsilon", epsilon), as_positive("w_max", w_max)
        out = {}
        for j in range(self.count):
            out[f"A{j}"], out[f"eA{j}"] = mats[j], epsilon * mats[j]
        out.update(
            eps=epsilon,
            k2=2 * kappa2,
            kappa2=kappa2,
            gamma=gamma3,
            c80=self.pc_scale(kappa2, gamma3, w_max),
            X2=0.5 * (X2 + X2.T),
        )
        if self.input_bound:
            if u_max is None:
                raise InvalidInput("u_max", u_max, "is required: the valid form bounds |K2 x| on ℰ(P)")
            out["u2"] = as_bound("u_max", u_max, p) ** 2
        return out

    def test(self, h: float, base: dict, solver: str = "CLARABEL"):
        """The margin solution at period h (``None`` if the LMIs fail there).

        Parameters
        ----------
        h : float
            The period [s].
        base : dict
            What :meth:`values` returned.
        solver : str
            The cvxpy solver.

        Returns
        -------
        object or None
            The solution (its margin t and values), or None.
        """
        values = dict(base, E=float(np.exp(-2 * base["kappa2"] * h)), h2=h * h)
        return margin_test(self.program, values, solver)

    def solve(  # noqa: PLR0913 (public keyword API)
        self,
        vertices,
        X2,
        h_min: float,
        *,
        h_max: float,
        kappa2: float,
        gamma3: float,
        epsilon: float,
        w_max: float,
        u_max=None,
        tol: float = 0.01,
        split: str = "margin",
        start: float | None = None,
        solver: str = "CLARABEL",
    ) -> Design:
        """Algorithm 5.2: bisect for the largest h̄ in [h_min, h_max] that passes, with its K2 and P_c.

        ``split`` "margin" or "midpoint" cut [h_min, h_max] as :func:`largest_feasible`; "grid" searches
        the fixed grid h_min + k·tol (:func:`ccbook.methods.sampled._algorithm52.grid_boundary`), cold
        or, with ``start`` (a previous h̄), warm: the same h̄ from any start when the feasible periods
        form an interval. Scalars: ``h_bar``, ``t`` (its margin), ``tests`` (solves), ``h_fail`` (the
        tested period just above h̄ that fails; grid only, else ``nan``) and ``start`` (``nan``: cold).

        Parameters
        ----------
        vertices : array_like, shape (N, n, n)
            The matrices (79)–(80) are imposed at.
        X2 : array_like, shape (n, n)
            Lemma 7's X2: Lemma 9 works inside ℰ(X2⁻¹).
        kappa2, gamma3, epsilon : float
            κ2, γ3 and ε of (79)–(80).
        w_max : float
            |w| ≤ w_max.
        u_max : float or array_like, shape (p,), optional
            The bound |K2 x| ≤ u_max on ℰ(P), when the problem was built with an input bound.
        h_min, h_max : float
            The search interval [s].
        tol : float
            The bisection's final width (or the grid step) [s].
        split : {"margin", "midpoint", "grid"}
            How the interval is cut.
        start : float, optional
            A previous h̄ (grid search only).
        solver : str
            The cvxpy solver.

        Returns
        -------
        Design
            K2, P_c and the scalars above.

        Raises
        ------
        InvalidInput
            h_max ≤ h_min, non-positive constants.
        InfeasibleDesign
            Naming Lemma 9 when the LMIs fail already at h_min.
        """
        h_min = as_positive("h_min", h_min)
        h_max = as_positive("h_max", h_max)
        if h_max <= h_min:
            raise InvalidInput("h_max", h_max, f"must exceed h_min = {h_min:g}")
        base = self.values(vertices, X2, kappa2, gamma3=gamma3, epsilon=epsilon, w_max=w_max, u_max=u_max)
        params = {"h_min": h_min, "h_max": h_max, "kappa2": kappa2, "gamma3": gamma3, "epsilon": epsilon}
        spent, margins_t = [], {}

        def test(h):
            t, found = self.test(h, base, solver)
            spent.append(self.program.problem.solver_stats.solve_time or 0.0)
            margins_t[h] = t
            return t, found

        tol = as_positive("tol", tol)
        h_fail = float("nan")
        if start is not None and split != "grid":
            raise InvalidInput("start", start, "a warm start needs split='grid'")
        try:
            if split == "grid":
                h_bar, sol, tests, h_fail = grid_boundary(test, h_min, h_max, step=tol, start=start)
            else:
                h_bar, sol, tests = largest_feasible(test, h_min, h_max, tol=tol, split=split)
        except InfeasibleDesign as exc:
            raise InfeasibleDesign(
                self.name,
                exc.reason,
                params,
                hint="lower kappa2, raise gamma3, or enlarge ℰ(P) (smaller p_ratio)",
                status="infeasible",
            ) from None
        search = np.array(sorted(margins_t.items()))
        t = float(search[search[:, 0] == h_bar, 1][0])
        start = float("nan") if start is None else float(start)
        scalars = {"h_bar": h_bar, "t": t, "tests": tests, "h_fail": h_fail, "start": start}
        return self._design(
            sol, search, scalars, base=base, u_max=u_max, spent=sum(spent), params=params, solver=solver
        )

    def _design(self, sol, search, scalars, *, base, u_max, spent, params, solver) -> Design:
        v = sol.values
        X, Pb = v["X"], 0.5 * (v["Pb"] + v["Pb"].T)
        Xi = np.linalg.inv(X)
        K2 = v["Y"] @ Xi
        Pc = base["c80"] * Xi.T @ Pb @ Xi
        Pc = 0.5 * (Pc + Pc.T)
        X2 = base["X2"]
        gap = float(np.linalg.eigvalsh(Pc - np.linalg.inv(X2))[0])
        reach = np.sqrt(np.einsum("ij,jk,ik->i", K2, X2, K2))
        checks = {"(80)": Check("(80)", gap >= -1e-9, gap, "λ_min(P_c − X2⁻¹) ≥ 0: ℰ(P_c) ⊂ ℰ(P)")}
        if u_max is not None:
            lim = np.broadcast_to(np.asarray(u_max, dtype=float), reach.shape)
            worst = float(np.max(reach / lim))
            checks["input_bound"] = Check(
                "input_bound",
                worst <= 1.0 + 1e-9,
                worst,
                "max_i |K2_i x| / u_max,i over ℰ(P) ≤ 1: û is never saturated where it is used",
            )
        matrices = {"K2": K2, "P1": Pb, "P2": X, "R1": v["R1"], "S": v["S"], "P_c": Pc, "search": search}
        return Design(
            name=self.name,
            form=self.form,
            matrices=matrices,
            scalars=scalars,
            solver=solver,
            status=sol.status,
            solve_time=spent,
            margins=sol.margins,
            checks=checks,
            params=params,
        )


Lemma9Design = Lemma9Problem  # deprecated alias (the old name), kept for one release
