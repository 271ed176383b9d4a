"""Chapter 7, Theorem 4: the complete unicycle tracking design and every hypothesis it rests on.

Steps (``form="valid"``)
------------------------
1. Reference bounds v̲_d, v̄_d, ω̄_d (98) and the workspace margin m (distance of the reference path to
   the walls). The wheel limits |v| ≤ v_max, |ω| ≤ ω_max hold when |τ1| ≤ τ̄1 = ω_max − ω̄_d and
   |τ2| ≤ τ̄2 = v_max − v̄_d (from (100)). The printed τ̄_i = ω̄_d + ω_max, v̄_d + v_max do not ensure
   them.
2. A share of τ̄_i goes to u0 (u0_i max), the rest to u_I (u_I,i max) (Remark 7, (115)).
3. ζ on the safe set must fit the smallest u_I budget: ‖e‖ ≤ r_e = (min_i u_I,i max − κ − F_max)/A_max
   on ℰ(R) (Lemma 10). The box |e_i| ≤ r_e/√3 is added to the faces of ℰ, with |e2|, |e3| ≤ m/√2
   (then ‖(e_x, e_y)‖ = ‖(e2, e3)‖ ≤ m keeps the robot in the workspace) and |e1| ≤ ē1 < π (the LPV
   vertices need it: with e1 free, sinc e1 < 0 is possible and the vertex LMIs are infeasible).
4. Lemma 11 (one LMI per vertex), then the checks: Lemma 10 and (115) per channel, e(0) ∈ ℰ(R),
   ℰ(R) inside the faces, the workspace margin, Assumption 9, and ``applied_law``: the proof is one of
   ideal sliding, so only the discontinuous law (109) is certified; the boundary layer (116) is
   solved, not certified (:func:`ccbook.methods.ism._hypotheses.applied_law`).

``form="thesis"`` uses the printed τ̄, shares, F_max, A_max, xy and the printed (114a); its design is
judged by the same checks.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ccbook._validation import as_positive
from ccbook.core._lru import Lru
from ccbook.errors import InfeasibleDesign, InvalidInput
from ccbook.lmi._record import Check, Design
from ccbook.methods.ism._hypotheses import applied_law
from ccbook.methods.ism._lemma11 import Lemma11Problem, a_max, error_polytope, f_max, umr_lpv
from ccbook.methods.ism._unit_vector import UnitVectorGain
from ccbook.sim._unicycle import B

__all__ = ["reference_data", "budget", "Theorem4Problem", "Theorem4Design"]

#: compiled Lemma 11 problems kept per design object, one per structure (which coordinates the faces
#: bound), the least recently used going first (about 3.5 MiB each; the bounds are Parameters)
KEPT = 4


def reference_data(reference, x_bounds, y_bounds, *, v_max, omega_max, t_final) -> dict:
    """Reference bounds and workspace margin; ``InvalidInput`` if the reference breaks a constraint."""
    v_max, omega_max = as_positive("v_max", v_max), as_positive("omega_max", omega_max)
    b = reference.bounds(t_final)
    if b["v_max"] >= v_max:
        raise InvalidInput("v_max", v_max, f"must exceed the reference speed v̄_d = {b['v_max']:.4g}")
    if b["omega_max"] >= omega_max:
        raise InvalidInput(
            "omega_max", omega_max, f"must exceed the reference turn rate ω̄_d = {b['omega_max']:.4g}"
        )
    margins = []
    for name, (lo, hi), (r_lo, r_hi) in (("x_bounds", x_bounds, b["x"]), ("y_bounds", y_bounds, b["y"])):
        if not lo < hi:
            raise InvalidInput(name, (lo, hi), "needs min < max")
        if not (lo <= r_lo and r_hi <= hi):
            raise InvalidInput(
                name, (lo, hi), f"the reference leaves the workspace: it spans [{r_lo:.3g}, {r_hi:.3g}]"
            )
        margins.append(min(r_lo - lo, hi - r_hi))
    return dict(b, margin=float(min(margins)))


def budget(p, data) -> tuple:
    """Steps 1-3 of the valid design: τ̄, u0_max, u_I max, F_max, A_max and the radius r_e of ‖e‖ on ℰ(R).

    ``p`` holds v_max, omega_max, d_max, kappa, u0_share; ``data`` is :func:`reference_data`'s output.
    A radius ≤ 0 means that no safe set can satisfy (115): the budget does not cover κ + F_max.
    """
    d_max = p["d_max"]
    if not 0 <= d_max < 1:
        raise InvalidInput("d_max", d_max, "must satisfy 0 ≤ d_max < 1")
    tau = np.array([p["omega_max"] - data["omega_max"], p["v_max"] - data["v_max"]])
    u0max = np.asarray(p["u0_share"], float) * tau
    u_i = tau - u0max
    fm = f_max(d_max, p["v_max"], p["omega_max"])
    am = a_max(umr_lpv((data["v_min"], data["v_max"]), p["omega_max"], d_max))
    radius = (float(np.min(u_i)) - p["kappa"] - fm) / am
    return tau, u0max, u_i, fm, am, radius


class Theorem4Problem:
    """Theorem 4 for one reference: Lemma 11's LMIs, the ISM gain (110) and the checks of (115).

    Deprecated alias: ``Theorem4Design``, this class's old name, stays importable for one release.

    Parameters
    ----------
    reference : ccbook.sim._unicycle.Reference
        The reference of :meth:`solve` unless a solve names its own (the compiled LMIs are kept per
        bound set, so one object serves every reference).
    form : {"valid", "thesis"}
    """

    def __init__(self, reference, form: str = "valid"):
        if form not in ("valid", "thesis"):
            raise InvalidInput("form", form, "must be 'valid' or 'thesis'")
        self.reference, self.form = reference, form
        self._cache: Lru[Lemma11Problem] = Lru(KEPT)

    def lemma11(
        self, v_range, omega_max, d_max, *, e1_bar, polytope_key, a_shift=None, scale=1.0
    ) -> Lemma11Problem:
        """The compiled LMIs for these bounds; in the valid form kept per structure, the bounds Parameters.

        In the valid form the vertices and the faces' bounds are Parameters (:meth:`Lemma11Problem.rebind`),
        so the store key is the structure alone, which coordinates the faces bound: a move of v_max,
        ω_max, d_max, κ or the shares re-solves the compiled problem. The printed form is kept per bound
        set (its LMIs do not depend on v_max, κ or the shares).

        Parameters
        ----------
        v_range : (float, float)
            The reference's linear velocity range [m/s].
        omega_max : float
            The bound of |ω| [rad/s].
        d_max : float
            The slips' bound.
        e1_bar : float
            The bound of |e1| [rad].
        polytope_key : (float, float or None, float or None)
            ``(xy, e1_bar, e_box)`` of :func:`error_polytope`.
        a_shift : float, optional
            The printed form's A_max shift.
        scale : float
            The solver's unit scale.

        Returns
        -------
        Lemma11Problem
        """
        model = umr_lpv(v_range, omega_max, d_max, e1_bar=e1_bar)
        polytope = error_polytope(*polytope_key)
        parametric = self.form == "valid"
        if parametric:  # the structure: which coordinate each face bounds
            key = tuple(int(k) for k in np.argmax(np.abs(polytope.b), axis=1))
        else:  # exact
            key = (tuple(map(float, v_range)), omega_max, d_max, e1_bar, polytope_key, a_shift, scale)

        def build():
            return Lemma11Problem(
                model, polytope, self.form, a_max_printed=a_shift, scale=scale, parametric=parametric
            )

        kept = self._cache.get(key, build)
        return kept.rebind(model, polytope, a_max_printed=a_shift, scale=scale) if parametric else kept

    def solve(self, p: dict, e0, solver: str = "CLARABEL", reference=None) -> Design:
        """Design for the case parameters ``p`` (see :mod:`ccbook.cases.umr`) and initial error e0.

        Parameters
        ----------
        p : mapping
            The case's values (bounds, κ, the horizon).
        e0 : array_like, shape (3,)
            The initial tracking error (97).
        solver : str
            The cvxpy solver.
        reference : Reference, optional
            The reference curve of this solve (default: the one the problem was made with).

        Returns
        -------
        Design
            Its checks are Theorem 4's hypotheses (:meth:`checks`).
        """
        data = reference_data(
            self.reference if reference is None else reference,
            p["x_bounds"],
            p["y_bounds"],
            v_max=p["v_max"],
            omega_max=p["omega_max"],
            t_final=p["t_final"],
        )
        d_max, kappa = p["d_max"], as_positive("kappa", p["kappa"])
        v_range = (data["v_min"], data["v_max"])
        valid_tau = np.array([p["omega_max"] - data["omega_max"], p["v_max"] - data["v_max"]])
        params = dict(p, form=self.form)
        if self.form == "valid":
            tau, u0max, u_i, fm, am, radius = budget(p, data)
            if radius <= 0:
                raise InfeasibleDesign(
                    "umr",
                    f"the sliding-mode budget min u_I,max = {np.min(u_i):.3g} "
                    f"does not cover κ + F_max = {kappa + fm:.3g}",
                    params,
                    hint="lower d_max or κ, give u_I a larger share (lower u0_share), or raise v_max",
                )
            e1_bar = min(radius / math.sqrt(3), p["e1_cap"])
            key = (data["margin"] / math.sqrt(2), e1_bar, radius / math.sqrt(3))
            lemma = self.lemma11(
                v_range, p["omega_max"], d_max, e1_bar=e1_bar, polytope_key=key, scale=radius / math.sqrt(3)
            )
        else:
            tau = np.array([p["omega_max"] + data["omega_max"], p["v_max"] + data["v_max"]])
            u0max, u_i = np.asarray(p["u0max_printed"], float), np.asarray(p["u_Imax_printed"], float)
            fm, am, radius = f_max(d_max, p["v_max"], p["omega_max"], form="thesis"), p["a_max_printed"], None
            lemma = self.lemma11(
                v_range, p["omega_max"], d_max, e1_bar=None, polytope_key=(p["xy"], None, None), a_shift=am
            )
        e0 = np.asarray(e0, float)
        try:
            design = lemma.solve(u0max, p["gamma"], e0 if p["through_e0"] else None, solver=solver)
        except InfeasibleDesign as exc:
            raise InfeasibleDesign(
                "umr",
                f"{exc.reason} (u0max = {np.round(u0max, 4).tolist()})",
                params,
                hint=exc.hint,
                status=exc.status,
            ) from None
        gain = UnitVectorGain(kappa, fm, am)
        checks = dict(design.checks)
        checks.update(
            self.checks(
                design, gain, lemma, data=data, tau=tau, valid_tau=valid_tau, u0max=u0max, u_i=u_i, e0=e0, p=p
            )
        )
        scalars = dict(
            design.scalars,
            kappa=kappa,
            f_max=fm,
            a_max=am,
            zeta_peak=gain.peak(design.matrices["R"]),
            e_radius=float("nan") if radius is None else radius,
            margin=data["margin"],
            v_d_min=data["v_min"],
            v_d_max=data["v_max"],
            omega_d_max=data["omega_max"],
        )
        mats = dict(design.matrices, tau_max=tau, u_Imax=u_i, u0max=u0max)
        return replace(design, name="umr", scalars=scalars, matrices=mats, checks=checks, params=params)

    def checks(self, design, gain, lemma, *, data, tau, valid_tau, u0max, u_i, e0, p) -> dict:
        """Lemma 10 and (115) per channel, e(0) ∈ ℰ(R), workspace, wheel limits, Assumption 9.

        Parameters
        ----------
        design : Design
            Lemma 11's design.
        gain : UnitVectorGain
            The gain (110).
        lemma : Lemma11Problem
            The problem that made ``design``.
        data : dict
            The reference's bounds (:func:`reference_data`).
        tau, valid_tau : ndarray, shape (2,)
            The wheel budget τ̄ and the largest one the wheel limits allow.
        u0max, u_i : ndarray, shape (2,)
            The linear and sliding-mode budgets per channel.
        e0 : array_like, shape (3,)
            The initial error.
        p : mapping
            The case's values.

        Returns
        -------
        dict
            Check name → :class:`Check`.
        """
        R, X1 = design.matrices["R"], design.matrices["X1"]
        fm_valid = f_max(p["d_max"], p["v_max"], p["omega_max"])
        am_valid = a_max(lemma.model)
        peak = UnitVectorGain(gain.kappa, fm_valid, am_valid).peak(R)
        out = {
            "applied_law": applied_law(
                p["controller"], chapter=7, peak=peak, margin=gain.kappa, width=p["eps"]
            )
        }
        for i in range(2):
            out[f"(115)[{i + 1}]"] = Check(
                f"(115)[{i + 1}]",
                peak <= u_i[i] * (1 + 1e-12) and u_i[i] + u0max[i] <= tau[i] * (1 + 1e-12),
                peak - u_i[i],
                f"κ + F_max + A_max max‖e‖ on ℰ(R) ≤ u_I{i + 1}max ≤ τ̄{i + 1} − u0_{i + 1}max "
                "(valid F_max, A_max)",
            )
        out["wheel_limits"] = Check(
            "wheel_limits",
            bool(np.all(tau <= valid_tau * (1 + 1e-12))),
            float(np.max(tau - valid_tau)),
            "τ̄ ≤ (ω_max − ω̄_d, v_max − v̄_d), so |ω| ≤ ω_max and |v| ≤ v_max",
        )
        reach = float(np.sqrt(np.linalg.eigvalsh(X1[1:, 1:])[-1]))
        out["workspace"] = Check(
            "workspace",
            reach <= data["margin"],
            reach,
            "max ‖(e2, e3)‖ on ℰ(R) ≤ distance of the reference to the walls",
        )
        lev = float(e0 @ R @ e0)
        out["e0_in_safe_set"] = Check("e0_in_safe_set", lev <= 1.0, lev, "e(0)ᵀ R e(0) ≤ 1")
        ctrb = np.hstack([B, lemma.model.A0 @ B, lemma.model.A0 @ lemma.model.A0 @ B])
        rank = int(np.linalg.matrix_rank(ctrb, tol=1e-9 * max(1.0, float(np.abs(ctrb).max()))))
        out["assumption_9"] = Check(
            "assumption_9",
            rank == 3,
            rank,
            "(A0, B) stabilizable: here controllable, rank [B, A0B, A0²B] = 3",
        )
        return out


Theorem4Design = Theorem4Problem  # deprecated alias (the old name), kept for one release
