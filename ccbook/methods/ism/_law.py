"""Integral sliding-mode control of chapter 3: the extended system, sliding variable, gain and law.

The controller (14) is u = σ(u0) + u_I: the linear part u0 = Kz (designed by :mod:`ccbook.methods.ism._aem`)
sees the sliding-mode dynamics (21); the integral sliding mode u_I = −ρ(z) sign(s) (18) removes the
matched perturbations from t = 0 on, because s(0) = 0 by construction (16).

Notes
-----
Extended system (12): z = (x, x_r), x_r = ∫(r − Cx), Ā = [A 0; −C 0], B̄ = [B; 0], F = [0; 1].
Sliding variable (16): s = G(z − z(0)) − G∫(Āz + B̄σ(u0) + Fr), so (17) ṡ = GB̄(u_I + w) + GΔ̄z.
With ρ(z) = α + w̄ + δ̄‖G‖‖z‖/‖GB̄‖ (19), s ṡ ≤ −α|GB̄||s|: s stays at 0. On ℰ(R) the gain never
exceeds α + w̄ + δ̄‖G‖/(‖GB̄‖ λ_min(R)^½), because max ‖z‖ over ℰ(R) is λ_min(R)^(−½); (20) prints
λ_max, the other end, so the printed condition can hold while |u_I| exceeds u_Imax.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ccbook._validation import as_matrix, as_nonnegative, as_positive
from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelLaw, kernel

__all__ = [
    "extended_system",
    "sliding_matrix",
    "projector",
    "IsmGain",
    "IsmController",
    "IsmLaw",
    "ism_step",
    "norm",
    "design_law",
    "MODES",
]

#: The law's modes, in the order of their code ``IsmLaw.mode``.
MODES = ("ism", "ism-continuous", "linear")


def extended_system(A, B, C) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ā, B̄, F of (12) for ẋ = Ax + Bu, y_r = Cx (one regulated output).

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, p)
    C : array_like, shape (1, n)
        The plant ẋ = Ax + Bu and its regulated output y_r = Cx; x_r integrates y_ref − y_r.

    Returns
    -------
    Abar : ndarray, shape (n+1, n+1)
    Bbar : ndarray, shape (n+1, p)
    F : ndarray, shape (n+1, 1)
    """
    A = as_matrix("A", A)
    n = A.shape[0]
    B = as_matrix("B", B, (n, None))
    C = as_matrix("C", C, (1, n))
    Abar = np.block([[A, np.zeros((n, 1))], [-C, np.zeros((1, 1))]])
    Bbar = np.vstack([B, np.zeros((1, B.shape[1]))])
    F = np.zeros((n + 1, 1))
    F[-1, 0] = 1.0
    return Abar, Bbar, F


def sliding_matrix(Bbar, kind: str = "transpose") -> np.ndarray:
    """G of (16): B̄ᵀ (``"transpose"``, [32]) or the left pseudoinverse B̄† (``"pinv"``, [33]).

    Raises ``InvalidInput`` if G B̄ is singular (then no sliding mode exists).

    Parameters
    ----------
    Bbar : array_like, shape (N, p)
        B̄ of (12).
    kind : {"transpose", "pinv"}
        Which G.

    Returns
    -------
    ndarray, shape (p, N)
        G, with G B̄ non-singular.

    Raises
    ------
    InvalidInput
        For another ``kind``, or if G B̄ is singular.
    """
    Bbar = as_matrix("Bbar", Bbar)
    if kind == "transpose":
        G = Bbar.T.copy()
    elif kind == "pinv":
        G = np.linalg.pinv(Bbar)
    else:
        raise InvalidInput("G", kind, "must be 'transpose' or 'pinv'")
    return require_nonsingular(G, Bbar)


def require_nonsingular(G, Bbar) -> np.ndarray:
    """Return G if det(G B̄) ≠ 0 (relative to ‖G‖‖B̄‖), else raise ``InvalidInput`` naming G."""
    G = as_matrix("G", G, (None, np.shape(Bbar)[0]))
    GB = G @ Bbar
    scale = np.linalg.norm(G, 2) * np.linalg.norm(Bbar, 2)
    if GB.shape[0] != GB.shape[1] or np.min(np.linalg.svd(GB, compute_uv=False)) <= 1e-10 * scale:
        raise InvalidInput("G", G, "G B̄ is singular: no integral sliding mode (det(G B̄) must be ≠ 0)")
    return G


def projector(Bbar, G) -> np.ndarray:
    """Γ = I − B̄(GB̄)⁻¹G of (21): what of Δ̄z the sliding mode cannot remove.

    Parameters
    ----------
    Bbar : array_like, shape (N, p)
        B̄ of (12).
    G : array_like, shape (p, N)
        The sliding matrix (:func:`sliding_matrix`).

    Returns
    -------
    ndarray, shape (N, N)
        Γ (Γ B̄ = 0).
    """
    Bbar = np.asarray(Bbar, float)
    return np.eye(Bbar.shape[0]) - Bbar @ np.linalg.solve(G @ Bbar, G)


@dataclass(frozen=True)
class IsmGain:
    """ρ(z) = α + w̄ + c‖z‖ with c = δ̄‖G‖/‖GB̄‖, the gain (19) of Lemma 4.

    Attributes
    ----------
    alpha : float
        Convergence margin α > 0.
    w_bar : float
        Bound of the matched perturbation in input units (|w| ≤ w̄ in (10a)).
    c : float
        Coefficient of ‖z‖.
    """

    alpha: float
    w_bar: float
    c: float

    @classmethod
    def from_bounds(cls, alpha, w_bar, delta_bar, *, G, Bbar) -> IsmGain:
        """(19) from α, w̄, δ̄ and G; validates the bounds.

        Parameters
        ----------
        alpha : float
            α > 0.
        w_bar, delta_bar : float
            w̄ ≥ 0 and δ̄ ≥ 0.
        G : array_like, shape (p, N)
            The sliding matrix.
        Bbar : array_like, shape (N, p)
            B̄ of (12).

        Returns
        -------
        IsmGain
        """
        alpha = as_positive("alpha", alpha)
        w_bar = as_nonnegative("w_bar", w_bar)
        delta_bar = as_nonnegative("delta_bar", delta_bar)
        c = delta_bar * np.linalg.norm(G, 2) / np.linalg.norm(G @ Bbar, 2)
        return cls(alpha, w_bar, float(c))

    def rho(self, z) -> np.ndarray | float:
        """ρ(z) for z of shape (N,) or (M, N).

        Parameters
        ----------
        z : array_like, shape (N,) or (M, N)

        Returns
        -------
        float or ndarray, shape (M,)
        """
        return self.alpha + self.w_bar + self.c * np.linalg.norm(np.asarray(z, float), axis=-1)

    def peak(self, R, end: str = "min") -> float:
        """Max of ρ over ℰ(R) (``end="min"``: with λ_min(R), exact) or the printed (20) (``"max"``).

        Parameters
        ----------
        R : array_like, shape (N, N)
            ℰ(R).
        end : {"min", "max"}
            λ_min(R) (exact) or the printed λ_max(R).

        Returns
        -------
        float
        """
        lam = np.linalg.eigvalsh(np.asarray(R, float))
        radius = lam[0] ** -0.5 if end == "min" else lam[-1] ** -0.5
        return float(self.alpha + self.w_bar + self.c * radius)


@kernel
def norm(z):
    """‖z‖ = √(Σ z_i²), z of shape (N,)."""
    acc = 0.0
    for v in z:
        acc += v * v
    return math.sqrt(acc)


@kernel
def ism_reset(law, state):
    """A new run: z(0) not seen yet (state = seen, G z(0), the integral of (16))."""
    state[0] = 0.0
    state[1] = 0.0
    state[2] = 0.0


@kernel
def ism_step(law, state, t, x, u, sig):
    """The law (14), u = σ(Kz) + u_I, at the extended state z = ``x``; signals (s, u_0, u_I); always sends.

    The integral of (16) is accumulated by explicit Euler with the law's ``dt``, once per call.
    """
    v, gz, gaz = 0.0, 0.0, 0.0
    for i in range(x.shape[0]):
        v += law.K[i] * x[i]
        gz += law.G[i] * x[i]
        gaz += law.GA[i] * x[i]
    if state[0] == 0.0:
        state[0], state[1] = 1.0, gz
    if law.mode == 2:
        sig[0], sig[1], sig[2] = 0.0, v, 0.0
        u[0] = v
        return True
    m = law.u0max
    u0 = m if v > m else (-m if v < -m else v)
    s = gz - state[1] - state[2]
    state[2] += law.dt * (gaz + law.gb * u0 + law.gfr)
    rho = law.alpha + law.w_bar + law.c * norm(x)
    if law.mode == 0:
        u_i = -rho * law.sign * (1.0 if s > 0 else (-1.0 if s < 0 else 0.0))
    else:
        u_i = -rho * law.sign * s / (abs(s) + law.tau)
    sig[0], sig[1], sig[2] = s, u0, u_i
    u[0] = u0 + u_i
    return True


class IsmLaw(NamedTuple):
    """The numbers of :class:`IsmController` (the law (14) with (16), (18)/(25), (19)).

    K, G and GĀ, tuples of N floats (no arrays: the compiled loops read them without reference
    counting); GB̄ and GF r; the level u0max of σ; α, w̄ and c of ρ; sgn(GB̄); the step
    dt of the integral; τ of (25); the mode's index in ``MODES``.
    """

    K: tuple
    G: tuple
    GA: tuple
    gb: float
    gfr: float
    u0max: float
    alpha: float
    w_bar: float
    c: float
    sign: float
    dt: float
    tau: float
    mode: int
    reset = ism_reset
    step = ism_step


class IsmController(KernelLaw):
    """u = σ(Kz) + u_I with the ISM (18) or its continuous version (25), or the linear part alone.

    Parameters
    ----------
    K : array_like, shape (1, N)
    G : array_like, shape (1, N)
    Abar, Bbar, F : arrays of (12)
    r : float
        Reference.
    u0max : float
        Level of the saturation σ applied to u0 = Kz.
    gain : IsmGain
    dt : float
        The simulation step: the integral of (16) is accumulated by explicit Euler, once per call.
    mode : {"ism", "ism-continuous", "linear"}
        "linear" sends u = Kz unsaturated (the actuator still saturates).
    tau : float
        τ of (25), for "ism-continuous".

    Notes
    -----
    The controller receives the extended state z = (x, x_r); x_r belongs to the controller but is
    simulated as a plant state, which gives it the same Euler step. Signals ``s``, ``u_0`` (the
    applied σ(u0)) and ``u_I`` are recorded. The law itself is :func:`ism_step` (its numbers
    :class:`IsmLaw`): the compiled loops run it, and this object calls it in plain Python.
    """

    p, state_size, signal_names = 1, 3, ("s", "u_0", "u_I")

    def __init__(  # noqa: PLR0913 (public keyword API)
        self, K, G, Abar, *, Bbar, F, r, u0max, gain: IsmGain, dt, mode="ism", tau=0.02
    ):
        if mode not in MODES:
            raise InvalidInput("mode", mode, "must be 'ism', 'ism-continuous' or 'linear'")
        K, G = as_matrix("K", K, (1, None)), as_matrix("G", G, (1, None))
        gb = float((G @ Bbar)[0, 0])
        self.u0max, self.gain, self.mode = as_positive("u0max", u0max), gain, mode
        self.dt, self.tau = as_positive("dt", dt), as_positive("tau", tau)
        self.sign = 1.0 if gb > 0 else -1.0
        self.kernel = IsmLaw(
            tuple(float(v) for v in K[0]),
            tuple(float(v) for v in G[0]),
            tuple(float(v) for v in (G @ Abar)[0]),
            gb,
            float((G @ F)[0, 0]) * float(r),
            self.u0max,
            float(gain.alpha),
            float(gain.w_bar),
            float(gain.c),
            self.sign,
            self.dt,
            self.tau,
            MODES.index(mode),
        )
        self.reset()


def design_law(cls, problem, design, *, r, dt, mode="ism", tau=0.02):
    """The law (14) of a Theorem 1 design, built as ``cls``.

    Parameters
    ----------
    cls : type
        :class:`IsmController` (or a class that takes its arguments).
    problem : Theorem1Problem
        The compiled :class:`~ccbook.methods.ism._theorem1.Theorem1Problem`: G of (16), Ā, B̄ and F of (12),
        and ``gain(design)``, the ρ of (19).
    design : Design
        Its solution: ``matrices["K"]`` and ``scalars["u0max"]``.
    r, dt, mode, tau
        As in :class:`IsmController`.
    """
    return cls(
        design.matrices["K"],
        problem.G,
        problem.Abar,
        Bbar=problem.Bbar,
        F=problem.F,
        r=r,
        u0max=design.scalars["u0max"],
        gain=problem.gain(design),
        dt=dt,
        mode=mode,
        tau=tau,
    )
