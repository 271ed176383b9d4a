"""Chapter 5, Theorem 3: the chain Lemma 7 → Lemma 8 → Lemma 9 → ε → exact check, compiled once.

Theorem 3 certifies the switched sampled law (68) (σ(Kx(t_k)) sent by rule (73), never faster than h_min,
outside ℰ(P); K2 x(t_k) every h̄ inside) for the LPV plant (67). Its chain, for one setting:

1. Lemma 7 (:mod:`~ccbook.methods.sampled._lemma7`): K, the safe set ℰ(R) and the switching set ℰ(P). In
   the valid form, up to ``threshold_rounds`` re-solves (a setting value; none if absent) require the ball
   of radius 1.05·ε (ε of the last ℰ(R)) around x(0) inside ℰ(R), Theorem 3's x(0) ∈ ℰ(R) − ℰ(R_s),
   stopping when the ε of the new ℰ(R) fits; the last feasible solve is kept (the plant's check says
   whether it fits).
2. Lemma 8 (:mod:`~ccbook.methods.sampled._lemma8`): the hold h_min with Lemma 7's K and R, (72) and (77).
3. Lemma 9 by Algorithm 5.2 (:mod:`~ccbook.methods.sampled._lemma9`): h̄, K2 and ℰ(P_c), on the LPV
   description around ℰ(P) (valid form).
4. ε of the forced hold, the valid Grönwall bound (:func:`~ccbook.methods.sampled._trigger.excursion_radius`,
   R_s = I/ε²) or the printed (74) (R_s = I/ε, the ball of radius √ε), and the largest level in ℰ(R) of
   the ball around x(0) (:func:`~ccbook.methods.sampled._trigger.threshold_level`).
5. The independent exact-discretisation check of h̄ (:func:`~ccbook.methods.sampled._zoh.sampled_check`).

Lemmas 8 and 9 both start from Lemma 7's result and not from each other: with ``parallel`` they are solved
at once (:func:`ccbook.lmi._parallel.beside`; the results are those of one after the other).

The plant comes in as data (:mod:`ccbook.methods.sampled._theorem3_data`): its vertices and limits, its
description around ℰ(P), and its own hypotheses in its own words (``certify``), and the options it runs
with. :mod:`ccbook.methods.sampled._box_data` makes them for a plant on a state box (section 5.4, your own
linear plant), :mod:`ccbook.methods.sampled._tracking_data` for the unicycle's error dynamics (119).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._parallel import beside
from ccbook.lmi._record import Design
from ccbook.methods.sampled._lemma7 import FORMS, Lemma7Problem
from ccbook.methods.sampled._lemma8 import Lemma8Check
from ccbook.methods.sampled._lemma9 import Lemma9Problem
from ccbook.methods.sampled._theorem3_data import ChainOptions, Theorem3Data
from ccbook.methods.sampled._trigger import excursion_radius, thesis_epsilon, threshold_level
from ccbook.methods.sampled._zoh import sampled_check

__all__ = ["Theorem3Problem"]


class Theorem3Problem:
    """Theorem 3's chain for one plant structure: Lemmas 7, 8 and 9 compiled once, re-solved per setting.

    Parameters
    ----------
    A0 : array_like, shape (n, n)
        Lemma 7's Metzler part (Assumption 7); the printed ε (74) uses A0 + A_max I.
    B : array_like, shape (n, p)
    D : array_like, shape (n, q)
        The disturbance channel of Lemmas 8 and 9 and of the hold's ε.
    polytope : Polytope
        The state constraints (70e).
    vertices : int
        Number N of matrices the decrease LMIs are imposed at.
    form : {"valid", "thesis"}
    lemma7_D : array_like, shape (n, q7), optional
        Lemma 7's disturbance channel (default ``D``).
    lemma7_bound, lemma9_bound : bool
        Lemma 7's |Kx| ≤ u_max on ℰ(R); Lemma 9's |K2 x| ≤ u_max on ℰ(P) (valid form only).
    options : ChainOptions, optional
        Default: one after the other, the bracket search, Lemma 8 unscaled.

    Examples
    --------
    Section 5.4's example at the workbook's setting (:mod:`ccbook.methods.sampled._box_data`):

    >>> from ccbook import get_case
    >>> from ccbook.methods.sampled import SECTION54, box_data, box_problem
    >>> setting = get_case("et-example").parse({})
    >>> problem = box_problem(SECTION54, "valid", setting["x_bar"])
    >>> design = problem.solve(box_data(SECTION54, setting, "valid"), setting)
    >>> round(design.scalars["h_bar"], 3), design.failures()
    (0.166, ['hold_unsaturated', 'x0_in_threshold_set'])
    """

    def __init__(
        self,
        A0,
        B,
        D,
        *,
        polytope: Polytope,
        vertices: int,
        form: str = "valid",
        lemma7_D=None,
        lemma7_bound: bool = False,
        lemma9_bound: bool = True,
        options: ChainOptions | None = None,
    ):
        if form not in FORMS:
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        options = ChainOptions() if options is None else options
        if options.search not in ("margin", "grid"):
            raise InvalidInput("options.search", options.search, "must be 'margin' or 'grid'")
        self.form, self.options = form, options
        D7 = D if lemma7_D is None else lemma7_D
        self.lemma7 = Lemma7Problem(
            A0, B, D7, polytope=polytope, vertices=vertices, form=form, input_bound=lemma7_bound
        )
        self.lemma8 = Lemma8Check(B, D, vertices, form=form)
        self.lemma9 = Lemma9Problem(B, D, vertices, form=form, input_bound=lemma9_bound)
        self.B, self.D = self.lemma8.B, self.lemma8.D
        self._ball: Lemma7Problem | None = None

    def lemma7_at(self, data: Theorem3Data, setting: Mapping[str, Any], *, solver="CLARABEL", ball=0.0):
        """Lemma 7 (70) at ``setting`` (γ, δ, c); with ``ball`` > 0 the ball around x(0) in ℰ(R): a Design.

        Parameters
        ----------
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        setting : mapping
            The case's values (the constants of :meth:`chain`).
        solver : str
            The cvxpy solver.
        ball : float
            The radius ε ≥ 0 of the ball around x(0) required in ℰ(R).

        Returns
        -------
        Design
        """
        opts = {k: setting[k] for k in ("gamma", "delta", "p_ratio")} | ({"x0_ball": ball} if ball else {})
        design = self._lemma7_design(ball)
        return design.solve(
            data.vertices, data.u_max, data.lemma7_w_max, x_bar=data.box, x0=data.x0, solver=solver, **opts
        )

    def lemma8_at(self, data: Theorem3Data, K, R, setting: Mapping[str, Any], *, solver="CLARABEL") -> Design:
        """Lemma 8 ((72), (77)) with Lemma 7's K and R at the hold h_min of ``setting`` (κ1, γ2).

        Parameters
        ----------
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        K : array_like, shape (p, n)
        R : array_like, shape (n, n)
            Lemma 7's gain and ellipsoid.
        setting : mapping
            The case's values (the constants of :meth:`chain`).
        solver : str
            The cvxpy solver.

        Returns
        -------
        Design
            A check: (72) and (77) as hypotheses.
        """
        opts = {k: setting[k] for k in ("h_min", "kappa1", "gamma2")}
        scaled = self.options.scaled_lemma8
        return self.lemma8.solve(data.vertices, K, R, w_max=data.w_max, solver=solver, scaled=scaled, **opts)

    def lemma9_at(self, vertices, X2, data: Theorem3Data, setting, *, solver="CLARABEL", start=None):
        """Lemma 9 by Algorithm 5.2 (h_min, h_max, tol, κ2, γ3, ε of ``setting``) inside ℰ(X2⁻¹): a Design.

        Parameters
        ----------
        vertices : array_like, shape (N, n, n)
            The matrices around ℰ(X2⁻¹).
        X2 : array_like, shape (n, n)
            Lemma 7's X2 (ℰ(P) with P = X2⁻¹).
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        setting : mapping
            The case's values (the constants of :meth:`chain`).
        solver : str
            The cvxpy solver.
        start : float, optional
            A previous h̄ where the grid search begins (None: cold).

        Returns
        -------
        Design
        """
        opts = {k: setting[k] for k in ("h_max", "kappa2", "gamma3", "epsilon", "tol")}
        opts.update(
            w_max=data.w_max, u_max=data.limits, split=self.options.search, start=start, solver=solver
        )
        return self.lemma9.solve(vertices, X2, setting["h_min"], **opts)

    def hold_radius(self, data: Theorem3Data, X1, h_min: float) -> float:
        """ε: the largest ‖x(t) − x(t_k)‖ over a hold of h_min from ℰ(X1⁻¹), at the vertices of ``model``.

        Parameters
        ----------
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        X1 : array_like, shape (n, n)
            R⁻¹.
        h_min : float
            The hold [s].

        Returns
        -------
        float
            ε.
        """
        verts = data.model.vertex_systems()
        return excursion_radius(verts, X1, self.B, D=self.D, u_max=data.limits, w_max=data.w_max, h_min=h_min)

    def largest_hold(
        self, data: Theorem3Data, design: Design, setting, *, h_hi: float, tol: float, solver="CLARABEL"
    ):
        """The largest hold h ∈ [h_min, h_hi] for which (72) holds with the design's K and R: ``(h, solves)``.

        Lemma 8's search (:meth:`ccbook.methods.sampled._lemma8.Lemma8Check.largest_hold`); h_min is
        covered exactly when it is at most this bound.

        Parameters
        ----------
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        design : Design
            The chain's design (K and R).
        setting : mapping
            The case's values (the constants of :meth:`chain`).
        h_hi : float
            The upper end of the search [s].
        tol : float
            The bracket's width at the end [s].
        solver : str
            The cvxpy solver.

        Returns
        -------
        (float, int)
            The largest hold and the number of solves.
        """
        K, R = design.matrices["K"], design.matrices["R"]
        opts = {k: setting[k] for k in ("kappa1", "gamma2")} | {"scaled": self.options.scaled_lemma8}
        opts.update(h_lo=setting["h_min"], h_hi=h_hi, w_max=data.w_max, tol=tol, solver=solver)
        return self.lemma8.largest_hold(data.vertices, K, R, **opts)

    def solve(self, data: Theorem3Data, setting: Mapping[str, Any], *, solver="CLARABEL", start=None):
        """The chain's :class:`~ccbook.lmi._record.Design` at ``data`` and ``setting`` (see :meth:`chain`).

        Parameters
        ----------
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        setting : mapping
            The case's values (the constants of :meth:`chain`).
        solver : str
            The cvxpy solver.
        start : float, optional
            A previous h̄ (None: cold).

        Returns
        -------
        Design
        """
        return self.chain(data, setting, solver=solver, start=start)["design"]

    def chain(self, data: Theorem3Data, setting: Mapping[str, Any], *, solver="CLARABEL", start=None) -> dict:
        """Every piece of the chain by name (module notes), and their union, ``design``.

        ``setting`` (the case parameters, a mapping of values) holds the constants: gamma, delta, p_ratio
        (Lemma 7), h_min, kappa1, gamma2 (Lemma 8), h_max, tol, kappa2, gamma3, epsilon (Lemma 9), shift
        (printed form) and optionally threshold_rounds. ``start`` (a previous h̄, or ``None``: cold) is where
        a grid search begins. The result also holds ``data``, ``model`` (its ``model``), ``model_P`` (the
        description around ℰ(P)) and what the plant's certificate adds.

        Parameters
        ----------
        data : Theorem3Data
            The plant's setting as the chain needs it (derived once per parse).
        setting : mapping
            The case's values (the constants of :meth:`chain`).
        solver : str
            The cvxpy solver.
        start : float, optional
            A previous h̄ (None: cold).

        Returns
        -------
        dict
            ``lemma7``, ``lemma8``, ``lemma9``, the checks, ``design`` and the items named above.

        Raises
        ------
        InvalidInput
            A setting of the other form, or bad constants.
        InfeasibleDesign
            Naming Lemma 7 or Lemma 9 when it has no solution (Lemma 8 is a check: its failure is a
            failed hypothesis of the design).
        """
        if data.form != self.form:
            raise InvalidInput(
                "data", data.form, f"is a setting of the other form: this chain is {self.form}"
            )
        l7 = self._lemma7(data, setting, solver)
        K, R, X2 = (l7.matrices[k] for k in ("K", "R", "X2"))
        model_p = data.around(X2)
        verts9 = model_p.vertex_systems() if self.form == "valid" else data.vertices
        l8, l9 = (beside if self.options.parallel else _in_turn)(
            lambda: self.lemma8_at(data, K, R, setting, solver=solver),
            lambda: self.lemma9_at(verts9, X2, data, setting, solver=solver, start=start),
        )
        check = sampled_check(model_p.vertex_systems(), self.B, l9.matrices["K2"], h_bar=l9.scalars["h_bar"])
        eps, radius, Rs = self._epsilon(data, l7, setting)
        level = threshold_level(R, radius, data.x0)
        out = {"lemma7": l7, "lemma8": l8, "lemma9": l9, "check": check, "radius": radius, "epsilon": eps}
        out.update(x0_threshold_level=level, model=data.model, model_P=model_p, solver=solver, data=data)
        cert = data.certify(out)
        out.update(cert.pieces)
        out["design"] = self._design(data, out, cert, Rs)
        return out

    def _lemma7_design(self, ball: float) -> Lemma7Problem:
        """Lemma 7 as compiled, or (``ball`` > 0) its variant with the x(0) ball, compiled on first use."""
        if not ball:
            return self.lemma7
        if self._ball is None:
            d = self.lemma7
            opts = {"polytope": d.polytope, "vertices": d.count, "form": d.form, "input_bound": d.input_bound}
            self._ball = Lemma7Problem(d.A0, d.B, d.D, x0_ball=True, **opts)
        return self._ball

    def _lemma7(self, data, setting, solver) -> Design:
        """Lemma 7, then (valid form) up to ``threshold_rounds`` re-solves with the ball (module notes)."""
        l7 = self.lemma7_at(data, setting, solver=solver)
        if self.form != "valid":
            return l7
        for _ in range(int(setting.get("threshold_rounds", 0))):
            eps = self.hold_radius(data, l7.matrices["X1"], setting["h_min"])
            if eps <= l7.params["x0_ball"]:
                break
            try:
                l7 = self.lemma7_at(data, setting, solver=solver, ball=1.05 * eps)
            except InfeasibleDesign:
                break
        return l7

    def _epsilon(self, data, l7, setting) -> tuple[float, float, np.ndarray]:
        """ε, the radius of the ball ℰ(R_s) and R_s: the valid bound, or (74) as printed (module notes)."""
        n = self.B.shape[0]
        if self.form == "valid":
            eps = self.hold_radius(data, l7.matrices["X1"], setting["h_min"])
            return eps, eps, np.eye(n) / eps**2
        K, R = l7.matrices["K"], l7.matrices["R"]
        h_min, shift = setting["h_min"], setting["shift"]
        eps = thesis_epsilon(self.lemma7.A0, shift, K, R=R, D=self.D, w_max=data.w_max, h_min=h_min)
        return eps["epsilon"], np.sqrt(eps["epsilon"]), np.eye(n) / eps["epsilon"]

    def _design(self, data, out, cert, Rs) -> Design:
        l7, l8, l9 = out["lemma7"], out["lemma8"], out["lemma9"]
        margins = {f"{d.name} {k}": m for d in (l7, l8, l9) for k, m in d.margins.items()}
        checks = {k: c for k, c in l7.checks.items() if k not in data.replaces}
        for lemma in (l8, l9):
            checks.update(
                {f"{lemma.name} {k}": replace(c, name=f"{lemma.name} {k}") for k, c in lemma.checks.items()}
            )
        checks.update(cert.checks)
        mats = dict(l7.matrices)
        mats.update({k: l9.matrices[k] for k in ("K2", "P1", "P2", "P_c")}, R_s=Rs, **cert.matrices)
        s9 = l9.scalars
        scalars = {"h_bar": s9["h_bar"], "lemma9_tests": s9["tests"], "lemma9_t": s9["t"]}
        if self.options.search == "grid":
            scalars.update(lemma9_h_fail=s9["h_fail"], lemma9_start=s9["start"])
        scalars.update(lemma8_t=l8.scalars["t"], varepsilon=out["epsilon"], worst_rho=out["check"]["worst"])
        scalars.update(x0_threshold_level=out["x0_threshold_level"], **cert.scalars)
        return Design(
            name=data.name,
            form=self.form,
            matrices=mats,
            scalars=scalars,
            solver=out["solver"],
            status=l9.status,
            solve_time=l7.solve_time + l8.solve_time + l9.solve_time,
            margins=margins,
            checks=checks,
            params=data.params,
        )


def _in_turn(first: Callable[[], Any], second: Callable[[], Any]) -> tuple[Any, Any]:
    """``(first(), second())``, one after the other (the chain without ``parallel``)."""
    return first(), second()
