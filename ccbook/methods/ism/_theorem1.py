"""Theorem 1 / Corollary 1: the complete chapter-3 design and the split of u_max (Algorithm 3.1).

u_max is shared between the sliding-mode part, |u_I| ≤ u_Imax, and the linear part,
|σ(u0)| ≤ u0max, with u_Imax + u0max ≤ u_max (Remark 1). The LMIs of Lemma 5 need u0max; the
condition (20) on u_Imax needs the safe set they return. Three ways to close that loop:

``"corrected"`` (default)
    ℰ(R) ⊂ 𝒫 bounds ‖z‖ on ℰ(R) a priori by z̄ = max ‖v‖ over the vertices v of 𝒫, so
    u_Imax = α + w̄ + c z̄ satisfies (20) before any solve; one solve with u0max = u_max − u_Imax.
``"algorithm"``
    Algorithm 3.1 as printed: u_Imax = u_max(1 − ν)^k until the LMIs are feasible and the printed
    loop condition (with λ_max) stops. The symbol ∧ is read as OR (section 2.1) for the LMI and
    (20) terms; the term "u_Imax > 0" can only be a guard (read as OR it never lets the loop end).
``"algorithm-corrected"``
    The same loop, stopped by the exact test max ρ over ℰ(R) = α + w̄ + c λ_min(R)^(−½) ≤ u_Imax.
``"fixed"``
    A given u_Imax (e.g. the thesis's printed 4.1761).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.optimize import linprog

import ccbook.limits as limits
from ccbook._validation import as_nonnegative, as_positive, as_scalar, as_vector
from ccbook.core.sets import Polytope
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._record import Check, Design
from ccbook.methods.ism._aem import AemOptions, AemProblem
from ccbook.methods.ism._law import IsmGain, extended_system, projector, sliding_matrix
from ccbook.sim.plants import require_controllable

__all__ = ["Theorem1Problem", "IsmDesign", "SPLITS"]

SPLITS = ("corrected", "algorithm", "algorithm-corrected", "fixed")
R_FLOOR = 1e-3  # the smallest |r̄| the LMIs use, as a share of the output range's half-width


class Theorem1Problem:
    """The chapter-3 design for (10): extended system, G, Lemma 5 LMIs, ISM gain and split.

    Deprecated alias: ``IsmDesign``, this class's old name, stays importable for one release.

    Parameters
    ----------
    A, B, C : arrays of (10)
    polytope : Polytope
        𝒫 of (13) in z = (x, x_r) coordinates.
    uncertainty : (E, F_u), optional
        Δ̄ = E Δ_c F_u in z coordinates, ‖Δ_c‖ ≤ δ̄.
    G : {"transpose", "pinv"}
    form : {"valid", "thesis"}
    through_z0, two_stage : bool
        See :class:`ccbook.methods.ism._aem.AemProblem`.
    D : array_like, shape (N, q), optional
        Where the disturbance w enters ż (z coordinates). Its matched part B̄(GB̄)⁻¹GD w is removed by
        the sliding mode (its bound is checked against ρ, ``matched_bound``); its unmatched part ΓD w
        enters the valid LMIs as a bounded input (:mod:`ccbook.methods.ism._aem`). The printed form has
        no such term: there a non-zero ΓD fails the hypothesis ``matching_condition``.
    disturbance_weight : float
        ε of :mod:`ccbook.methods.ism._aem` (the unmatched disturbance's share of the attractive level).
    name : str
        The design's name (``Design.name``, shown in reports and errors).

    Examples
    --------
    The pendulum of section 3.4 linearised (u_max = 6, w̄ = 2.19, δ̄ = 0.1734, r = π/18):

    >>> import numpy as np
    >>> from ccbook import Theorem1Problem, Polytope
    >>> A, B, C = np.array([[0.0, 1.0], [-6.94, 0.0]]), np.array([[0.0], [2.0]]), np.array([[1.0, 0.0]])
    >>> box = Polytope.box([10 * np.pi / 45, 10 * np.pi / 35, 2.5])
    >>> E, Fu = np.array([[0.0], [1.0], [0.0]]), np.array([[1.0, 0.0, 0.0]])
    >>> ism = Theorem1Problem(A, B, C, polytope=box, uncertainty=(E, Fu), through_z0=False)
    >>> design = ism.solve(6.0, 2.19, 0.1734, r=np.pi / 18, alpha=0.1, gamma=50.0)
    >>> design.feasible, design.matrices["R"].shape
    (True, (3, 3))
    """

    def __init__(  # noqa: PLR0913 (public keyword API)
        self,
        A,
        B,
        C,
        *,
        polytope: Polytope,
        uncertainty=None,
        G: str = "transpose",
        form: str = "valid",
        through_z0: bool = True,
        two_stage: bool = False,
        name: str = "ism",
        D=None,
        disturbance_weight: float = 0.1,
    ):
        self.Abar, self.Bbar, self.F = extended_system(A, B, C)
        require_controllable(self.Abar, self.Bbar, "(Ā, B̄)")
        self.G = sliding_matrix(self.Bbar, G)
        self.Gamma = projector(self.Bbar, self.G)
        self.polytope, self.form, self.name = polytope, form, name
        N = self.Abar.shape[0]
        self.D = np.zeros((N, 0)) if D is None else np.asarray(D, float).reshape(N, -1)
        self.matched = np.linalg.solve(self.G @ self.Bbar, self.G @ self.D)  # (p, q)
        self.unmatched = self.Gamma @ self.D  # (N, q)
        self.has_unmatched = bool(np.linalg.norm(self.unmatched) > 1e-10)
        self.aem = AemProblem(
            [self.Abar],
            self.Bbar,
            polytope,
            F=self.F,
            Gamma=self.Gamma,
            uncertainty=uncertainty,
            disturbance=self.D.shape[1] if self.has_unmatched else 0,
            name=name,
            options=AemOptions(form, through_z0, two_stage, disturbance_weight=disturbance_weight),
        )
        self.z_radius = float(np.max(np.linalg.norm(polytope.vertices(), axis=1)))
        c_out = np.append(np.asarray(C, float).reshape(-1), 0.0)
        ones = np.ones(polytope.k)
        low = linprog(c_out, A_ub=polytope.b, b_ub=ones, bounds=(None, None)).fun
        high = -linprog(-c_out, A_ub=polytope.b, b_ub=ones, bounds=(None, None)).fun
        self.r_range = (float(low), float(high))

    def design_reference(self, r: float) -> float:
        """The reference r̄ the LMIs use: r, or ±``R_FLOOR`` of the output range where |r| is smaller.

        Parameters
        ----------
        r : float
            The reference y_ref.

        Returns
        -------
        float
            r̄ with |r̄| ≥ |r| and the sign of r (+ for r = 0).

        Notes
        -----
        The reference enters the proof of (23) through the S-procedure term γ(r² − zᵀPz) with
        ℰ(P_r) = ℰ(P/r²) and the link (23d) r²X2 ⪰ X1, which has no solution X2 at r = 0 and is badly
        scaled for tiny r (Clarabel stops ``optimal_inaccurate``). A design for r̄ holds for every
        |r| ≤ r̄: the term only needs r² ≤ r̄², and the equilibrium z_c is linear in r, so
        z_c(r)ᵀ P_r̄ z_c(r) ≤ z_c(r̄)ᵀ P_r̄ z_c(r̄). The floor is ``R_FLOOR`` of the output range's
        half-width.
        """
        floor = R_FLOOR * 0.5 * (self.r_range[1] - self.r_range[0])
        return float(math.copysign(max(abs(r), floor), r))

    def solve(  # noqa: PLR0913 (public keyword API)
        self,
        u_max,
        w_bar,
        delta_bar,
        *,
        r,
        alpha,
        gamma,
        z0=None,
        split: str = "corrected",
        u_Imax=None,
        nu: float = 0.2,
        solver: str = "CLARABEL",
        disturbance=None,
        remainder: float = 0.0,
    ) -> Design:
        """The design for one setting; raises ``InfeasibleDesign`` with a hint when there is none.

        ``w_bar`` is the matched bound the gain ρ (19) uses, in input units. ``disturbance`` is the
        bound |w| ≤ w̄ of the disturbance entering through ``D`` (with it, the unmatched part enters
        the LMIs and ``matched_bound`` checks ‖(GB̄)⁻¹GD‖ w̄ + ``remainder`` < w_bar + α, the bound of
        the whole matched perturbation, ``remainder`` covering any other matched term such as a
        linearisation error: Lemma 4 then holds with the margin α' = w_bar + α − that bound > 0).

        Parameters
        ----------
        u_max : float
            The actuator bound |u| ≤ u_max of (10), shared as u_Imax + u0max ≤ u_max (Remark 1).
        w_bar : float
            w̄ of (19), ≥ 0.
        delta_bar : float
            δ̄, the bound of ‖Δ_c‖, ≥ 0.
        r : float
            The constant reference y_ref, strictly inside the output constraints.
        alpha : float
            α > 0 of (19).
        gamma : float
            γ > 0 of the LMIs (23).
        z0 : array_like, shape (n+1,), optional
            The initial extended state, required in ℰ(R) when the problem was built ``through_z0``.
        split : {"corrected", "algorithm", "algorithm-corrected", "fixed"}
            How u_max is split (module notes).
        u_Imax : float, optional
            The sliding-mode budget of ``split="fixed"``.
        nu : float
            ν ∈ (0, 1), the step of Algorithm 3.1 (u_Imax ← (1 − ν) u_Imax).
        solver : str
            The cvxpy solver.
        disturbance : float, optional
            The bound w̄ of the disturbance entering through ``D``.
        remainder : float
            Any other matched term's bound (≥ 0).

        Returns
        -------
        Design
            R, K, X1, X2, G, Γ, R_p and the split's scalars; its checks are the hypotheses of Theorem 1.

        Raises
        ------
        InvalidInput
            A bound out of range, r outside the output constraints, an unknown split.
        InfeasibleDesign
            No split of u_max leaves the LMIs feasible (the hint names the knob).
        """
        u_max, w_bar = as_positive("u_max", u_max), as_nonnegative("w_bar", w_bar)
        delta_bar, gamma = as_nonnegative("delta_bar", delta_bar), as_positive("gamma", gamma)
        r = as_scalar("r", r)
        if not self.r_range[0] < r < self.r_range[1]:
            raise InvalidInput("r", r, f"must lie strictly inside the output constraints {self.r_range}")
        r_design = self.design_reference(r)
        if z0 is not None:
            z0 = as_vector("z0", z0, self.Abar.shape[0])
        if split not in SPLITS:
            raise InvalidInput("split", split, "must be one of " + ", ".join(SPLITS))
        gain = IsmGain.from_bounds(alpha, w_bar, delta_bar, G=self.G, Bbar=self.Bbar)
        params = {
            "u_max": u_max,
            "w_bar": w_bar,
            "delta_bar": delta_bar,
            "r": r,
            "alpha": gain.alpha,
            "gamma": gamma,
            "split": split,
            "form": self.form,
        }

        w_dist = 0.0 if disturbance is None else as_nonnegative("disturbance", disturbance)
        params["disturbance"] = w_dist
        Dw = self.unmatched * w_dist if self.has_unmatched else None

        def attempt(u_i):
            return self.aem.solve(u_max - u_i, gamma, r_design, dbar=delta_bar, z0=z0, solver=solver, Dw=Dw)

        iterations = 1
        if split in ("corrected", "fixed"):
            if split == "fixed":
                u_i = as_positive("u_Imax", u_Imax)
            else:
                u_i = gain.alpha + gain.w_bar + gain.c * self.z_radius
            if u_i >= u_max:
                raise InfeasibleDesign(
                    self.name,
                    f"u_Imax needed for w̄ = {w_bar:g} is {u_i:.4g}, which exceeds u_max = {u_max:g}",
                    params,
                    hint="raise u_max or lower w̄, δ̄ or α",
                )
            try:
                design = attempt(u_i)
            except InfeasibleDesign as exc:
                raise InfeasibleDesign(
                    self.name,
                    f"{exc.reason} (u0max = {u_max - u_i:.4g})",
                    params,
                    hint="the linear part has too little input: raise u_max, lower w̄ or γ",
                    status=exc.status,
                ) from None
        else:
            design, u_i, iterations = self._algorithm(
                attempt, gain, u_max, nu=nu, delta_bar=delta_bar, printed=split == "algorithm", params=params
            )
        design = self._finish(design, gain, u_max, u_i=u_i, params=params, iterations=iterations)
        if disturbance is None:
            return design
        return replace(design, checks={**design.checks, **self._disturbance_checks(gain, w_dist, remainder)})

    def _disturbance_checks(self, gain, w_dist, remainder) -> dict[str, Check]:
        need = float(np.abs(self.matched).sum(axis=1).max()) * w_dist + float(remainder)
        room = gain.w_bar + gain.alpha
        out = {
            "matched_bound": Check(
                "matched_bound",
                need < room,
                need,
                f"bound ‖(GB̄)⁻¹GD‖w̄ + remainder of the matched perturbation < w̄ + α of ρ = {room:.4g}",
            )
        }
        if self.form == "thesis":
            gap = float(np.linalg.norm(self.unmatched, 2)) * w_dist
            out["matching_condition"] = Check(
                "matching_condition",
                not self.has_unmatched or gap == 0.0,
                gap,
                "‖ΓD‖ w̄ = 0: the printed LMIs have no term for a disturbance the sliding mode cannot remove",
            )
        return out

    def _algorithm(self, attempt, gain, u_max, *, nu, delta_bar, printed, params):
        nu = as_positive("nu", nu)
        if nu >= 1:
            raise InvalidInput("nu", nu, "must lie in (0, 1)")
        u_i, k = u_max, 0
        while u_i > 1e-6 * u_max and k < limits.MAX_ALGORITHM_STEPS:
            k += 1
            try:
                design = attempt(u_i)
            except InfeasibleDesign:
                design = None
            if design is not None and self._stops(design, gain, u_i, delta_bar=delta_bar, printed=printed):
                return design, u_i, k
            u_i -= nu * u_i
        raise InfeasibleDesign(
            self.name,
            f"Algorithm 3.1 ended after {k} steps without a design",
            params,
            hint="raise u_max or lower w̄",
        )

    def _stops(self, design, gain, u_i, *, delta_bar, printed) -> bool:
        R = design.matrices["R"]
        if not printed:
            return gain.peak(R, "min") <= u_i
        slack = u_i - gain.w_bar - gain.alpha
        if delta_bar == 0:
            return slack > 0
        ratio = np.linalg.norm(self.G @ self.Bbar, 2) / (delta_bar * np.linalg.norm(self.G, 2))
        return not np.sqrt(np.linalg.eigvalsh(R)[-1]) > ratio * slack

    def _finish(self, design, gain, u_max, *, u_i, params, iterations) -> Design:
        R = design.matrices["R"]
        peak, printed_peak = gain.peak(R, "min"), gain.peak(R, "max")
        checks = dict(design.checks)
        checks["(20)"] = Check("(20)", peak <= u_i, peak, "max of ρ over ℰ(R) (λ_min) ≤ u_Imax")
        checks["budget"] = Check(
            "budget",
            u_i + design.matrices["u0max"][0] <= u_max * (1 + 1e-12),
            u_i + design.matrices["u0max"][0],
            "u_Imax + u0max ≤ u_max",
        )
        scalars = dict(
            design.scalars,
            u_max=u_max,
            u_Imax=u_i,
            u0max=float(design.matrices["u0max"][0]),
            alpha=gain.alpha,
            w_bar=gain.w_bar,
            rho_c=gain.c,
            rho_peak=peak,
            rho_peak_printed=printed_peak,
            iterations=iterations,
        )
        n = self.Abar.shape[0] - 1
        R_p = np.linalg.inv(np.linalg.inv(R)[:n, :n])  # the shadow ℰ(R_p) on x (section 3.3)
        mats = dict(design.matrices, G=self.G, Gamma=self.Gamma, R_p=R_p)
        return replace(design, name=self.name, matrices=mats, scalars=scalars, checks=checks, params=params)

    def gain(self, design: Design) -> IsmGain:
        """The ρ of (19) a design was made with.

        Parameters
        ----------
        design : Design
            A design of this problem.

        Returns
        -------
        IsmGain
        """
        s = design.scalars
        return IsmGain(s["alpha"], s["w_bar"], s["rho_c"])


IsmDesign = Theorem1Problem  # deprecated alias (the old name), kept for one release
