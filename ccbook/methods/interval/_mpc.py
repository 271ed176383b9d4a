"""Problem 1: MPC over the sampled interval predictor (35), built once with cvxpy Parameters.

Given ẑ_{k,0} = ẑ_k, choose s_0, …, s_{N−1} to minimise

    V_N = ẑ_{k,N}ᵀ W ẑ_{k,N} + Σ_{m<N} (ẑ_{k,m}ᵀ H ẑ_{k,m} + s_mᵀ M s_m)                         (44)

subject to i) every predicted interval inside 𝒳 (r_i ẑ_{k,m} ≤ 1, r_i = (−b_i⁻, b_i⁺), m = 1…N) and, in the
workbook, also between the samples (the bound of :mod:`ccbook.methods.interval._intersample`, m = 0…N−1),
ii) |s_m| ≤ u_max, iii) ẑ_{k,N} ∈ ℛ, with ẑ_{k,m+1} the predictor (35) itself.

Notes ----- **Exact treatment of the piecewise-linear predictor.** (35) is affine on each region where the
signs of ẑ (for z⁺, z⁻) and of the velocity c (for the bound φ̄) are fixed: ẑ_{m+1} = F_m ẑ_m + H_m s_m +
e_m (:meth:`ccbook.methods.interval._predictor.SampledPredictor.affine_piece`). The QP is compiled once in
the inputs alone (the predictions ẑ = G s + c are Parameters) and each solve is restricted to one region
sequence by linear sign constraints, so its prediction *is* the predictor (35): constraints and cost are
exact. A call starts from the regions of the warm start (the previous plan shifted) and descends: where a
sign constraint binds (zero slack, positive multiplier: the optimum presses against a region boundary), the
neighbouring regions across it are tried and kept if the cost drops; with no binding sign constraint the
point satisfies the KKT conditions of the piecewise problem and the search stops. The cost decreases
strictly at every accepted move, so the search ends: at a point optimal in its region that no boundary move
improves (a local optimum of Problem 1), or once a move gains less than ``rel_tol`` of the cost. The tests
compare it with a brute-force grid search over the inputs for short horizons.

The terminal constraint iii) is softened by a slack with an exact-penalty weight (from far away it
cannot be met in N steps, and Problem 1 would be infeasible); i) is softened the same way so the
controller always has an input, and every step reports whether a slack was needed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from ccbook.errors import InvalidInput
from ccbook.methods.interval._intersample import excursion_matrix
from ccbook.methods.interval._predictor import SampledPredictor
from ccbook.methods.interval._safe_set import interval_faces

__all__ = ["IntervalMPC", "MpcStep"]

PENALTY = 1e4


@dataclass(frozen=True)
class MpcStep:
    """The result of one MPC call.

    Attributes
    ----------
    u : ndarray, shape (N, p)
        The input sequence (the first row is applied).
    trajectory : ndarray, shape (N+1, 2n)
        The true predictor (35) under ``u``.
    cost : float
        The true cost of Problem 1 (with the exact slacks) along ``trajectory``.
    status : str
        ``"local optimum"`` (no boundary move improves), ``"within tolerance"`` (the last move improved
        the cost by less than ``rel_tol``) or ``"iteration limit"``.
    iterations : int
        QP solves used.
    terminal_slack, state_slack : float
        How far iii) and i) were missed along the true trajectory (0 when met).
    solve_time : float
        Seconds in ``Problem.solve`` over all iterations.
    """

    u: np.ndarray
    trajectory: np.ndarray
    cost: float
    status: str
    iterations: int
    terminal_slack: float
    state_slack: float
    solve_time: float


class IntervalMPC:
    """Problem 1 for one predictor size, polytope, horizon and weights; compiled once.

    Parameters
    ----------
    n, p : int
        Plant dimensions (the predictor has 2n states).
    polytope : Polytope
        𝒳 of (29).
    N : int
        Horizon (≥ 1).
    W, H : array_like, shape (2n, 2n), symmetric positive definite
    M : array_like, shape (p, p), symmetric positive definite
    max_iter : int
        Most QP solves per call.
    rel_tol : float
        Stop when a boundary move lowers the cost by less than this fraction.
    """

    def __init__(
        self, n, p, polytope, *, N=10, W=None, H=None, M=None, max_iter: int = 20, rel_tol: float = 1e-4
    ):
        if int(N) != N or N < 1:
            raise InvalidInput("N", N, "must be an integer ≥ 1")
        self.n, self.p, self.N, self.max_iter, self.rel_tol = n, p, int(N), int(max_iter), float(rel_tol)
        m = 2 * n
        self.W = _weight("W", np.eye(m) if W is None else W, m)
        self.H = _weight("H", 1e3 * np.eye(m) if H is None else H, m)
        self.M = _weight("M", 1e-4 * np.eye(p) if M is None else M, p)
        self.faces = interval_faces(polytope)
        self._scale = max(np.max(np.abs(self.W)), np.max(np.abs(self.H)), np.max(np.abs(self.M)))
        Wh, Hh, Mh = (np.linalg.cholesky(X / self._scale).T for X in (self.W, self.H, self.M))
        N_, k = self.N, self.faces.shape[0]
        self._Q = np.kron(np.eye(N_), Hh)
        self._Q[-m:, -m:] = Wh
        n_sign = (2 * N_ - 1) * m
        self.par = {
            "SG": cp.Parameter((n_sign, N_ * p), name="signs G"),
            "Sc": cp.Parameter(n_sign, name="signs c"),
            "QG": cp.Parameter((N_ * m, N_ * p), name="Q G"),
            "Qc": cp.Parameter(N_ * m, name="Q c"),
            "FG": cp.Parameter(((N_ + 1) * k, N_ * p), name="faces G"),
            "Fc": cp.Parameter((N_ + 1) * k, name="faces c"),
            "LG": cp.Parameter((m, N_ * p), name="X1^-1/2 G_N"),
            "Lc": cp.Parameter(m, name="X1^-1/2 c_N"),
            "u_max": cp.Parameter(N_ * p, nonneg=True, name="u_max"),
            "r": cp.Parameter(nonneg=True, name="sqrt(rho)"),
        }
        par = self.par
        u = cp.Variable(N_ * p, name="u")
        sT = cp.Variable(nonneg=True, name="terminal slack")
        sX = cp.Variable((N_ + 1) * k, nonneg=True, name="state slack")
        cost = cp.sum_squares(par["QG"] @ u + par["Qc"]) + cp.sum_squares(np.kron(np.eye(N_), Mh) @ u)
        cost += PENALTY * (sT + cp.sum(sX))
        self._signs = par["SG"] @ u + par["Sc"] >= 0
        cons = [
            self._signs,
            cp.abs(u) <= par["u_max"],
            par["FG"] @ u + par["Fc"] <= 1.0 + sX,
            cp.norm(par["LG"] @ u + par["Lc"], 2) <= par["r"] + sT,
        ]
        self.problem = cp.Problem(cp.Minimize(cost), cons)
        if not self.problem.is_dpp():
            raise InvalidInput("MPC", N, "the problem is not DPP")
        self._u = u

    def configure(self, sampled: SampledPredictor, X1, rho) -> None:
        """Set the predictor (h, w bounds, u_max) and the terminal set ℛ = {ẑᵀX1⁻¹ẑ ≤ ρ}.

        Parameters
        ----------
        sampled : SampledPredictor
            The sampled predictor (h, w bounds, u_max).
        X1 : array_like, shape (2n, 2n)
            The terminal set's matrix (Lemma 6's X1), diagonal and positive.
        rho : float
            The terminal level ρ.
        """
        x1 = np.diag(np.asarray(X1, dtype=float)) if np.ndim(X1) == 2 else np.asarray(X1, dtype=float)
        if sampled.n != self.n or x1.shape != (2 * self.n,) or np.any(x1 <= 0) or not rho > 0:
            raise InvalidInput("X1", X1, f"needs a positive diagonal of length {2 * self.n} and ρ > 0")
        self.sampled = sampled
        self.x1, self.rho = x1, float(rho)
        self._l = 1.0 / np.sqrt(x1)
        self.par["u_max"].value = np.tile(sampled.u_max, self.N)
        Gamma, Phi, r = excursion_matrix(sampled), sampled.Phi, self.faces
        drift = np.abs(r) @ Phi
        self._w_up = np.maximum(r, 0.0) @ Gamma + drift  # weight of c_j when c_j ≥ 0
        self._w_down = -(np.maximum(-r, 0.0) @ Gamma + drift)  # weight of c_j when c_j < 0
        self.par["r"].value = np.sqrt(self.rho)

    def prediction(self, z0, sz, sc) -> tuple[np.ndarray, ...]:
        """(G, c, SG, Sc, FG, Fc) on one region sequence.

        (ẑ_1; …; ẑ_N) = G u + c, SG u + Sc ≥ 0 inside it, and FG u + Fc ≤ 1 is constraint i): the
        inter-sample bound r_i ẑ_m + w(σ_m)ᵀc_m of every face over [t_m, t_m + h] (m = 0 … N−1; it is
        linear because the sign σ_m of c_m is fixed in the region), then r_i ẑ_N ≤ 1. ``sz``, ``sc``
        have shape (N, 2n) (the signs of ẑ_m and c_m, m = 0 … N−1); ``u`` stacks u_0, …, u_{N−1}.
        The sign rows are those of ẑ_1 … ẑ_{N−1} and of c_0 … c_{N−1}.

        Parameters
        ----------
        z0 : array_like, shape (2n,)
            ẑ_0.
        sz, sc : array_like, shape (N, 2n)
            The signs of ẑ_m and c_m.

        Returns
        -------
        tuple of ndarray
            G, c, SG, Sc, FG, Fc.
        """
        m, p, N = 2 * self.n, self.p, self.N
        ip = self.sampled.ip
        G, c = np.zeros((N * m, N * p)), np.zeros(N * m)
        SG, Sc = np.zeros(((2 * N - 1) * m, N * p)), np.zeros((2 * N - 1) * m)
        k = self.faces.shape[0]
        FG, Fc = np.zeros(((N + 1) * k, N * p)), np.zeros((N + 1) * k)
        prev_G, prev_c = np.zeros((m, N * p)), np.asarray(z0, dtype=float)
        for i in range(N):
            F, Hm, e, C = self.sampled.affine_piece(sz[i], sc[i])
            cols = slice(i * p, (i + 1) * p)
            vz, vc = np.where(sz[i], 1.0, -1.0), np.where(sc[i], 1.0, -1.0)
            if i > 0:
                rows = slice((i - 1) * m, i * m)
                SG[rows], Sc[rows] = vz[:, None] * prev_G, vz * prev_c
            rows = slice((N - 1 + i) * m, (N + i) * m)
            cG = C @ prev_G
            cG[:, cols] += ip.calB
            cc = C @ prev_c + ip.delta
            SG[rows], Sc[rows] = vc[:, None] * cG, vc * cc
            W = np.where(sc[i][None, :], self._w_up, self._w_down)
            rows = slice(i * k, (i + 1) * k)
            FG[rows], Fc[rows] = self.faces @ prev_G + W @ cG, self.faces @ prev_c + W @ cc
            rows = slice(i * m, (i + 1) * m)
            G[rows] = F @ prev_G
            G[rows, cols] += Hm
            c[rows] = F @ prev_c + e
            prev_G, prev_c = G[rows], c[rows]
        FG[N * k :], Fc[N * k :] = self.faces @ prev_G, self.faces @ prev_c
        return G, c, SG, Sc, FG, Fc

    def true_cost(self, trajectory, u) -> tuple[float, float, float]:
        """(cost, terminal slack, state slack) of Problem 1 along a true trajectory, as the QP poses it.

        The cost carries the penalty of every row of i) (the inter-sample rows at ẑ_0 … ẑ_{N−1} with the true
        signs of c_m, and r_i ẑ_N); the state slack reported is the excess of the predicted intervals over 𝒳
        at the samples ẑ_1 … ẑ_N. The applied periods are certified by the hand-over check
        (:mod:`ccbook.methods.interval._handover`), with a sharper bound than these linear rows.

        Parameters
        ----------
        trajectory : array_like, shape (N+1, 2n)
            The true predictor ẑ_0 … ẑ_N (35) under ``u``.
        u : array_like, shape (N, p)
            The inputs.

        Returns
        -------
        (float, float, float)
        """
        z, u = np.asarray(trajectory), np.atleast_2d(u)
        stage = np.einsum("ij,jk,ik->", z[:-1], self.H, z[:-1]) + np.einsum("ij,jk,ik->", u, self.M, u)
        sT = max(0.0, float(np.sqrt(np.sum(z[-1] ** 2 / self.x1))) - np.sqrt(self.rho))
        c = self.sampled.ip.velocity(z[:-1], u)
        rows = z[:-1] @ self.faces.T + np.einsum("mj,fj->mf", np.maximum(c, 0.0), self._w_up)
        rows += np.einsum("mj,fj->mf", np.minimum(c, 0.0), self._w_down)
        sX = float(np.sum(np.maximum(z[1:] @ self.faces.T - 1.0, 0.0)))
        between = float(np.sum(np.maximum(rows - 1.0, 0.0)))
        last = float(np.sum(np.maximum(self.faces @ z[-1] - 1.0, 0.0)))
        value = (stage + z[-1] @ self.W @ z[-1]) / self._scale + PENALTY * (sT + between + last)
        return float(value), sT, sX

    def solve(self, z0, guess=None, solver: str = "CLARABEL") -> MpcStep:
        """One MPC call from ẑ_k = z0; ``guess`` (shape (N, p)) gives the first region sequence.

        Parameters
        ----------
        z0 : array_like, shape (2n,)
            ẑ_k.
        guess : array_like, shape (N, p), optional
            Inputs whose region sequence the first QP uses.
        solver : str
            The cvxpy solver.

        Returns
        -------
        MpcStep
            The input sequence, the cost and the region iterations.
        """
        sampled, m, N, p = self.sampled, 2 * self.n, self.N, self.p
        z0 = np.asarray(z0, dtype=float)
        u_seq = np.zeros((N, p)) if guess is None else np.clip(guess, -sampled.u_max, sampled.u_max)
        traj = sampled.run(z0, u_seq)
        signs = [sampled.pattern(traj[i], u_seq[i]) for i in range(N)]
        sz, sc = np.array([a for a, _ in signs]), np.array([b for _, b in signs])
        best, spent, status = None, 0.0, "iteration limit"
        for it in range(1, self.max_iter + 1):
            G, c, SG, Sc, FG, Fc = self.prediction(z0, sz, sc)
            par = self.par
            par["SG"].value, par["Sc"].value = SG, Sc
            par["QG"].value, par["Qc"].value = self._Q @ G, self._Q @ c
            par["FG"].value, par["Fc"].value = FG, Fc
            par["LG"].value, par["Lc"].value = self._l[:, None] * G[-m:], self._l * c[-m:]
            start = time.perf_counter()
            self.problem.solve(solver=solver)
            spent += time.perf_counter() - start
            if self._u.value is None:
                break
            u_new = np.clip(self._u.value.reshape(N, p), -sampled.u_max, sampled.u_max)
            traj = sampled.run(z0, u_new)
            cost, sT, sX = self.true_cost(traj, u_new)
            if best is not None and cost >= best.cost - 1e-9 * (1.0 + abs(best.cost)):
                status = "local optimum"
                break
            small_step = best is not None and cost >= best.cost * (1.0 - self.rel_tol)
            best = MpcStep(u_new, traj, cost, status, it, sT, sX, spent)
            if small_step:
                status = "within tolerance"
                break
            slack = SG @ u_new.reshape(-1) + Sc
            dual = np.asarray(self._signs.dual_value, dtype=float)
            active = (np.abs(slack) <= 1e-7 * (1.0 + np.max(np.abs(Sc)))) & (
                dual > 1e-9 * (1.0 + np.max(dual))
            )
            if not np.any(active):
                status = "local optimum"
                break
            flip_z = np.vstack([np.zeros((1, m), bool), active[: (N - 1) * m].reshape(N - 1, m)])
            sz, sc = sz ^ flip_z, sc ^ active[(N - 1) * m :].reshape(N, m)
        if best is None:
            cost, sT, sX = self.true_cost(traj, u_seq)
            return MpcStep(u_seq, traj, cost, "no solution", self.max_iter, sT, sX, spent)
        return MpcStep(
            best.u, best.trajectory, best.cost, status, it, best.terminal_slack, best.state_slack, spent
        )


def _weight(name, X, m) -> np.ndarray:
    X = np.asarray(X, dtype=float)
    if X.ndim == 0:
        X = X * np.eye(m)
    if X.shape != (m, m) or not np.all(np.isfinite(X)) or np.max(np.abs(X - X.T)) > 1e-12 * np.max(np.abs(X)):
        raise InvalidInput(name, X, f"must be a finite symmetric {m} × {m} matrix (or a scalar)")
    if np.linalg.eigvalsh(X)[0] <= 0:
        raise InvalidInput(name, X, "must be positive definite")
    return X
