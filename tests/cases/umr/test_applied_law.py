"""The law applied is the law certified (issue 18, §1b), attacked from ∂ℰ(R) with solve_ivp (both references).

Theorem 4's proof is one of ideal sliding: the default law (109) is certified; the boundary layer (116)
is solved, not certified (hypothesis ``applied_law``). The attack integrates the error dynamics (99)
with LSODA at tight tolerances, from the boundary points where the continuous law pushes outwards
fastest, with the slips constant at the corners ±d_max:

* the certified default in ideal sliding (the Filippov solution on s = 0, i.e. the equivalent control)
  stays inside, level ≤ 1 + 1e-6, with the equivalent control inside Lemma 10's bound ζ − κ;
* the continuous law (116) from the same starts leaves ℰ(R) (as issue 18 found), while ‖s‖ stays under
  the boundary-layer bound ε(ζ̄/κ − 1) the failed check reports.

The equations are written here, from (99)-(100), not taken from the package's kernels.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ccbook.cases import get_case

TOL = {"method": "LSODA", "rtol": 1e-10, "atol": 1e-13, "max_step": 0.01}
HORIZON = 3.0


@pytest.fixture(scope="module", params=["umr-lemniscate", "umr-sine"])
def loop(request):
    case = get_case(request.param)
    p = case.parse({})
    design = case.design(p)
    s = design.scalars
    return {
        "p": p,
        "design": design,
        "R": design.matrices["R"],
        "K": design.matrices["K"],
        "u0max": design.matrices["u0max"],
        "gain": (s["kappa"], s["f_max"], s["a_max"]),
        "ref": case.reference(p),
        "case": case,
    }


def _zeta(lp, e):
    kappa, fm, am = lp["gain"]
    return kappa + fm + am * float(np.linalg.norm(e))


def _ideal(lp, t, e, t0, d):
    """Ideal sliding: ė1 = σ(K1e), ė2 = σ(K2e) (s ≡ 0, GA0 = 0), ė3 of (99) at the ω that realises it."""
    _, _, _, vd, wd = lp["ref"](t0 + t)
    sig = np.clip(lp["K"] @ e, -lp["u0max"], lp["u0max"])
    d1, d2 = d
    tau1 = (sig[0] + d1 * wd) / (1 + d1)
    om = wd - tau1
    tau2 = (sig[1] - (1 + d1) * om * e[2] + d2 * vd * math.cos(e[0])) / (1 + d2)
    return sig, tau1, tau2, om, vd * math.cos(e[0]) - tau2, vd


def _ideal_rhs(lp, t0, d):
    def rhs(t, e):
        sig, _, _, om, _, vd = _ideal(lp, t, e, t0, d)
        return [sig[0], sig[1], -(1 + d[0]) * om * e[1] + vd * math.sin(e[0])]

    return rhs


def _continuous_rhs(lp, t0, d, eps):
    """(116) with the integral of (107) as two more states; y = (e, ∫(GA0e + σ(Ke))), e(0) fixed."""
    vmax, wmax = lp["p"]["v_max"], lp["p"]["omega_max"]

    def rhs(t, y, e0):
        e = y[:3]
        _, _, _, vd, wd = lp["ref"](t0 + t)
        sig = np.clip(lp["K"] @ e, -lp["u0max"], lp["u0max"])
        s = e[:2] - e0[:2] - y[3:]
        tau = sig - _zeta(lp, e) * s / (np.linalg.norm(s) + eps)
        om = min(max(wd - tau[0], -wmax), wmax)
        v = min(max(vd * math.cos(e[0]) - tau[1], -vmax), vmax)
        rot = (1 + d[0]) * om
        de = (
            wd - om - om * d[0],
            rot * e[2] - v * d[1] + vd * math.cos(e[0]) - v,
            -rot * e[1] + vd * math.sin(e[0]),
        )
        return [*de, sig[0], sig[1]]

    return rhs


@pytest.fixture(scope="module")
def starts(loop):
    return _starts(loop)


def test_the_worst_starts_point_outwards_under_116_and_inwards_in_ideal_sliding(loop, starts):
    """Why no ε certifies (116) on ℰ(R): at s = 0 its u_I is 0, so V̇(0) is that of u0 alone."""
    for rate, e0, t0, d in starts:
        assert rate > 0
        ideal = _ideal_rhs(loop, t0, d)(0.0, e0)
        assert 2 * e0 @ loop["R"] @ np.asarray(ideal) < 0


def _starts(lp, count=3):
    """Boundary points, reference times and slip corners where (116) starts outwards fastest."""
    rng = np.random.default_rng(7)
    chol = np.linalg.cholesky(np.linalg.inv(lp["R"]))
    dm = lp["p"]["d_max"]
    corners = [(a * dm, b * dm) for a in (-1, 1) for b in (-1, 1)]
    out = []
    for _ in range(400):
        u = rng.normal(size=3)
        e0 = chol @ (u / np.linalg.norm(u))
        t0 = float(rng.uniform(0.0, lp["ref"].period))
        for d in corners:
            rate = _continuous_rhs(lp, t0, d, lp["p"]["eps"])(0.0, np.r_[e0, 0.0, 0.0], e0)[:3]
            out.append((2 * e0 @ lp["R"] @ np.asarray(rate), e0, t0, d))
    out.sort(key=lambda c: -c[0])
    return out[:count]


def _levels(R, e):
    return np.einsum("ij,jk,ik->i", e, R, e)


def test_default_law_is_the_discontinuous_one_and_the_boundary_layer_is_not_certified(loop):
    case = loop["case"]
    assert loop["p"]["controller"] == "ism" and loop["design"].certified
    assert loop["design"].checks["applied_law"].passed
    smooth = case.design(case.parse({"controller": "ism-continuous"}))
    assert smooth.feasible and not smooth.certified and smooth.failures() == ["applied_law"]
    kappa = loop["gain"][0]
    bound = loop["p"]["eps"] * (smooth.scalars["zeta_peak"] / kappa - 1)
    assert smooth.checks["applied_law"].value == pytest.approx(bound, rel=1e-12)
    assert "(116)" in smooth.checks["applied_law"].detail
    linear = case.design(case.parse({"controller": "linear"}))
    assert not linear.certified and linear.failures() == ["applied_law"]


def test_certified_default_in_ideal_sliding_stays_in_the_safe_set_from_its_boundary(loop, starts):
    kappa = loop["gain"][0]
    for _, e0, t0, d in starts:
        sol = solve_ivp(_ideal_rhs(loop, t0, d), (0.0, HORIZON), e0, **TOL)
        assert sol.success
        lev = _levels(loop["R"], sol.y.T)
        assert lev.max() <= 1 + 1e-6 and lev[-1] < 0.9  # inside, and attracted
        for t, e in zip(sol.t, sol.y.T):
            sig, tau1, tau2, om, v, _ = _ideal(loop, t, e, t0, d)
            u_eq = np.hypot(tau1 - sig[0], tau2 - sig[1])
            assert u_eq <= _zeta(loop, e) - kappa + 1e-12  # Lemma 10: the sliding mode exists
            assert abs(v) <= loop["p"]["v_max"] and abs(om) <= loop["p"]["omega_max"]


@pytest.mark.parametrize(("eps", "excess"), [(None, 1e-2), (1e-3, 1e-6)])
def test_boundary_layer_law_leaves_the_safe_set_within_its_reported_layer(loop, starts, eps, excess):
    """At the default ε and at ε/10: the excess falls with ε but stays (s = 0 gives u_I = 0 at t = 0)."""
    eps = loop["p"]["eps"] if eps is None else eps
    bound = eps * (loop["design"].scalars["zeta_peak"] / loop["gain"][0] - 1)
    worst = 0.0
    for _, e0, t0, d in starts:
        sol = solve_ivp(
            _continuous_rhs(loop, t0, d, eps), (0.0, HORIZON), np.r_[e0, 0.0, 0.0], args=(e0,), **TOL
        )
        assert sol.success
        e = sol.y[:3].T
        worst = max(worst, _levels(loop["R"], e).max())
        s = e[:, :2] - e0[:2] - sol.y[3:].T
        assert np.linalg.norm(s, axis=1).max() <= bound
    assert worst > 1 + excess  # the excess of issue 18: not an integration error
