"""The safe set ℛ of Lemma 6 (42): its level, the checks its proof needs, and the printed chain (39)–(41).

ℛ = {ẑ : ẑᵀ X1⁻¹ ẑ ≤ ρ} lives in the predictor space R^{2n}. Its checks:

- ``safe_set_in_constraints``: every interval [x̲, x̄] with ẑ ∈ ℛ lies in 𝒳, i.e. max over ℛ of
  r_i ẑ = (ρ r_i X1 r_iᵀ)^½ ≤ 1 with r_i = (−b_i⁻, b_i⁺) (the corrected (39));
- ``input_bound_on_safe_set``: Assumption 5, |û| ≤ u_max on ℛ, bounded orthant by orthant;
- ``per_piece_worst_level``, ``inter_sample_in_constraints``, ``predictor_metzler``,
  ``comparison_bounds_nonnegative``: the exact conditions of :mod:`ccbook.methods.interval._pieces`, by
  which every form is judged;
- ``discretisation_budget`` (dissipation form): an a-priori bound of d_kᵀX1⁻¹d_k over ℛ, which must be
  ≤ 1 for ℛ to be invariant whatever the discretisation error does (see
  :mod:`ccbook.methods.interval._feedback`); the thesis form has its own ``(39) printed``.

Notes
-----
The thesis's ε (40)–(41) is reproduced by :func:`thesis_constants` exactly as printed, including
what the proof contradicts: R0 = X1R̃0X1 (the change of variables gives X1⁻¹R̃0X1⁻¹),
k_ξ = 1 − e^{−νh} in (41) but ξν⁻¹(1 − e^{−νh}) in (58), q̄ = αε⁻¹ in (39) (the level of (42) is
α⁻¹ε), and b̄ read as diag(b, b) (both bounds in 𝒳). ξ is the smallest constant with
‖e^{𝒜0 t}‖ ≤ ξe^{−νt} on [0, h] (A0 has a Jordan block, so no such ξ exists on [0, ∞)).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from ccbook.lmi._record import Check, Design
from ccbook.methods.interval._certificate import invariance_checks
from ccbook.methods.interval._predictor import SampledPredictor, sign_patterns

__all__ = ["interval_faces", "design_record", "thesis_constants", "orthant_gains"]


def interval_faces(polytope) -> np.ndarray:
    """Rows r_i = (−b_i⁻, b_i⁺), shape (k, 2n): the interval [x̲, x̄] lies in 𝒳 iff r_i z ≤ 1 ∀i."""
    b = polytope.b
    return np.hstack([-np.maximum(-b, 0.0), np.maximum(b, 0.0)])


def orthant_gains(K0, K1, K2) -> np.ndarray:
    """K_s = K0 + K1 S − K2 (I − S) for every orthant S, shape (2^{2n}, p, 2n): û = K_s ẑ + S1 δ_k there."""
    return np.array([K0 + K1 * s - K2 * (1.0 - s) for s in sign_patterns(K0.shape[1])])


def _support(rows, x1, rho) -> np.ndarray:
    """Max over {ẑᵀX1⁻¹ẑ ≤ ρ} of each row·ẑ, for diagonal X1 = diag(x1)."""
    return np.sqrt(rho * np.einsum("...j,j,...j->...", rows, x1, rows))


def _reach(sampled: SampledPredictor, x1, rho, *, Ks, S1d_max) -> np.ndarray:
    """Entrywise bound of |d_k| over ℛ = {ẑᵀX1⁻¹ẑ ≤ ρ} under û, shape (2n,).

    On orthant s the velocity is c = (𝒜0 + G_s + ℬK_s) ẑ + δ + ℬ S1 d_k; each |c_j| is bounded by the
    support of its row over ℛ (maximised over the orthants) plus |δ_j| + |ℬ_j| |S1 d_k|, and
    |d_k| ≤ |δ_k| + Φ* |c|.
    """
    ip = sampled.ip
    reach = np.zeros(2 * ip.n)
    for s, Ks_ in zip(sign_patterns(2 * ip.n), Ks):
        C = ip.calA0 + ip.calA1 * s - ip.calA2 * (1.0 - s) + ip.calB @ Ks_
        reach = np.maximum(reach, _support(C, x1, rho))
    return np.abs(sampled.delta_k) + sampled.Phi @ (reach + np.abs(ip.delta) + np.abs(ip.calB) @ S1d_max)


def design_record(designer, sampled, sol, *, values, params, solver) -> Design:
    """The :class:`Design` of a solved Lemma 6: gains, ℛ, scalars and the checks of the module notes."""
    x1 = sol.values["x1"]
    K = [sol.values[f"Y{i}"].T / x1 for i in range(4)]
    P = np.diag(1.0 / x1)
    alpha, mu = values["alpha"], values["mu"]
    mats = {"X1": np.diag(x1), "P": P, "K0": K[0], "K1": K[1], "K2": K[2], "S1": K[3]}
    scal = {"alpha": alpha, "r0_bound": mu, "log_det_X1": float(np.sum(np.log(x1)))}
    checks = {}
    if designer.form == "dissipation":
        R0 = P @ np.diag(sol.values["r0"]) @ P
        rho = values["rho"]
        s1d_max = (1 - designer.theta) * sampled.u_max
        d_top = _reach(sampled, x1, rho, Ks=orthant_gains(*K[:3]), S1d_max=s1d_max)
        budget = float(np.sum(d_top**2 / x1))
        checks["discretisation_budget"] = Check(
            "discretisation_budget",
            budget <= 1.0,
            budget,
            "a-priori bound of d_kᵀX1⁻¹d_k over ℛ ≤ 1: then d_kᵀR0d_k ≤ ε and ℛ is invariant",
        )
        scal.update(rho=rho, epsilon=mu, budget=budget)
    else:
        R0 = np.diag(x1) @ np.diag(sol.values["r0"]) @ np.diag(x1)
        const = thesis_constants(
            sampled, designer.polytope, x1, K=K, r0=sol.values["r0"], gamma=values["gamma"]
        )
        rho = const["epsilon"] / alpha
        printed_39 = (alpha / const["epsilon"]) * (_block_b(designer.polytope.b) ** 2 @ x1)
        checks["(39) printed"] = Check(
            "(39) printed", bool(np.all(printed_39 <= 1.0)), float(printed_39.max()), "q̄ b̄X1b̄ᵀ ≤ 1, q̄ = α/ε"
        )
        scal.update({k: float(v) for k, v in const.items()})
        scal.update(gamma=values["gamma"], rho=rho)
        d_top = np.abs(sampled.delta_k) + const["phi_max"]
    mats.update(R0=R0, R=P / rho)
    faces = _support(designer.faces, x1, rho)
    checks["safe_set_in_constraints"] = Check(
        "safe_set_in_constraints",
        bool(faces.max() <= 1.0 + 1e-9),
        float(faces.max()),
        "max over ℛ of r_i ẑ ≤ 1: every interval of ℛ lies in 𝒳",
    )
    u_top = np.max(_support(orthant_gains(*K[:3]), x1, rho), axis=0) + np.abs(K[3]) @ d_top
    ratio = float(np.max(u_top / sampled.u_max))
    checks["input_bound_on_safe_set"] = Check(
        "input_bound_on_safe_set",
        ratio <= 1.0 + 1e-9,
        ratio,
        "max over ℛ of |û_j| / u_max,j ≤ 1 (Assumption 5)",
    )
    exact, facts = invariance_checks(sampled, mats, faces=designer.faces, level=rho)
    for key in (
        "per_piece_worst_level",
        "inter_sample_in_constraints",
        "predictor_metzler",
        "comparison_bounds_nonnegative",
    ):
        checks[key] = exact[key]
    scal.update(facts)
    return sol.to_design(
        f"lemma 6 ({designer.form})", designer.form, mats, scalars=scal, checks=checks, params=params
    )


def _block_b(b) -> np.ndarray:
    """b̄ read as diag(b, b), shape (2k, 2n): both bounds of the interval in 𝒳."""
    Z = np.zeros_like(b)
    return np.block([[b, Z], [Z, b]])


def _xi(A, nu, h, *, samples: int = 401) -> float:
    """Smallest ξ with ‖e^{A t}‖ ≤ ξ e^{−ν t} on a grid of [0, h] (the bound the proof uses)."""
    return max(np.linalg.norm(expm(A * t), 2) * np.exp(nu * t) for t in np.linspace(0.0, h, samples))


def thesis_constants(sampled: SampledPredictor, polytope, x1, *, K, r0, gamma) -> dict:
    """ε of Lemma 6 by (40)–(41) exactly as printed, with every intermediate constant.

    Parameters
    ----------
    sampled : SampledPredictor
    polytope : Polytope
        𝒳 of (29).
    x1 : ndarray, shape (2n,)
        diag(X1).
    K : sequence of 4 ndarray, shape (p, 2n)
        K0, K1, K2, S1.
    r0 : ndarray, shape (2n,)
        diag(R̃0).
    gamma : float

    Returns
    -------
    dict
        ν, ξ, k_ξ, k_e1, k_e2, L, ζ, ẽ, c1…c8, φ_max, q1, q2, δ̄_k, λ_max(R0), ε (keys as in the thesis).
    """
    ip = sampled.ip
    n2 = 2 * ip.n
    nrm = lambda M: float(np.linalg.norm(np.atleast_2d(M), 2))  # noqa: E731
    K0, K1, K2, S1 = K
    X1, P = np.diag(x1), np.diag(1.0 / x1)
    R0 = X1 @ np.diag(r0) @ X1
    lam = float(np.max(np.linalg.eigvalsh(R0)))
    nu = abs(float(np.max(np.linalg.eigvals(ip.A0).real)))
    xi = _xi(ip.calA0, nu, sampled.h)
    k_xi = 1.0 - np.exp(-nu * sampled.h)
    k_e1 = 1.0 + xi / nu * np.exp(k_xi) * k_xi
    k_e2 = k_e1 * k_xi
    A1n, A2n, Bn = nrm(ip.calA1), nrm(ip.calA2), nrm(ip.calB)
    L = 2.0 * max(A1n, A2n)
    b = polytope.b
    zeta = np.sqrt(2 * b.shape[0] / np.max(np.linalg.eigvalsh(b.T @ b)))
    u_bar = float(np.linalg.norm(sampled.u_max))
    Bb = sampled.Bbar
    tA0, tA1, tA2 = sampled.Abar + Bb @ K0, sampled.GA1 + Bb @ K1, sampled.GA2 + Bb @ K2
    tS1 = np.eye(n2) + Bb @ S1
    Kbar = nrm(K0) + nrm(K1) + nrm(K2)
    PB = P @ Bb
    e_t = (k_e1 * (xi + 1) + k_xi * (A1n + A2n)) * zeta + k_xi * (Bn * u_bar + lam**-0.5)
    c = {
        "c1": (nrm(tA0) + nrm(tA1) + nrm(tA2)) * nrm(PB) * Kbar,
        "c2": (0.5 * nrm(K0) + nrm(K1) + nrm(K2)) * nrm(PB @ K0)
        + (nrm(K0) + 0.5 * nrm(K1) + nrm(K2)) * nrm(PB @ K1)
        + (nrm(K0) + nrm(K1) + 0.5 * nrm(K2)) * nrm(PB @ K2),
        "c3": nrm(tS1.T @ PB) * Kbar,
        "c4": nrm(PB) * Kbar,
        "c5": nrm(S1.T @ Bb.T @ PB) * Kbar,
    }
    root = 1.0 / (1.0 + np.sqrt(n2))
    c["c6"] = root * (k_e1 * xi - nrm(sampled.Abar) - L * nrm(sampled.G) + A1n + A2n)
    c["c7"] = root * (k_e1 - nrm(sampled.Abar) - L * nrm(sampled.G))
    c["c8"] = root * k_e1 * k_xi
    phi_max = (c["c6"] + c["c7"]) * zeta + c["c8"] * (Bn * u_bar + lam**-0.5)
    q1 = 2 * c["c3"] * e_t
    q2 = (
        2 * (c["c1"] * zeta + c["c2"] * e_t + (c["c4"] + np.sqrt(n2) * c["c5"]) * phi_max) * e_t
        + c["c3"] ** 2 * lam
        + 4 * gamma * (1 + n2) * (c["c6"] ** 2 + c["c7"] ** 2) * zeta
        + k_e2 * Bn**2 * u_bar**2
    )
    w_max = float(np.max(np.abs(np.concatenate([ip.w_lo, ip.w_hi]))))
    delta_bar = 2 * nrm(ip.calD) * w_max
    eps = lam * delta_bar**2 + q1 * delta_bar + q2
    return dict(
        nu=nu,
        xi=xi,
        k_xi=k_xi,
        k_e1=k_e1,
        k_e2=k_e2,
        L=L,
        zeta=zeta,
        e_tilde=e_t,
        **c,
        phi_max=phi_max,
        q1=q1,
        q2=q2,
        delta_bar=delta_bar,
        lambda_max_R0=lam,
        epsilon=eps,
    )
