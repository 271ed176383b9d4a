"""The descriptor-method LMIs (ccbook.methods.sampled._krasovskii): a benchmark and the solver options."""

import cvxpy as cp
import numpy as np

from ccbook.lmi._program import Lmi, LmiProgram
from ccbook.methods.sampled._algorithm52 import largest_feasible
from ccbook.methods.sampled._krasovskii import OPTIONS, margin_test
from ccbook.methods.sampled._lemma8 import Lemma8Check, lemma8_lmis
from ccbook.methods.sampled._lemma9 import Lemma9Problem
from ccbook.methods.sampled._zoh import spectral_radii
from ccbook.sim.plants import EtExamplePlant

# Fridman's benchmark: ẋ = Ax + BKx(t_k) is stable under periodic sampling up to h ≈ 1.72 only.
A_B = np.array([[0.0, 1.0], [0.0, -0.1]])
B_B = np.array([[0.0], [0.1]])
K_B = np.array([[-3.75, -11.5]])


def _analysis(h):
    """The time-varying-delay LMI of the module notes with P free (κ = 0, no disturbance)."""
    n = 2
    var = {
        "R": cp.Variable((n, n), symmetric=True),
        "P2": cp.Variable((n, n)),
        "P3": cp.Variable((n, n)),
        "S1": cp.Variable((n, n), symmetric=True),
        "R1": cp.Variable((n, n), symmetric=True),
        "S12": cp.Variable((n, n)),
    }
    par = {
        "A0": cp.Parameter((n, n)),
        "kR": cp.Parameter((n, n), symmetric=True),
        "BK": cp.Parameter((n, n)),
        "E": cp.Parameter(pos=True),
        "h2": cp.Parameter(pos=True),
        "gamma": cp.Parameter(pos=True),
    }
    lmis = lemma8_lmis(B_B, np.zeros((n, 1)), 1, form="valid") + [
        Lmi("R ≻ 0", lambda v: v["R"], positive=True)
    ]
    program = LmiProgram("benchmark", var, par, lmis=lmis, maximize_margin=True)
    values = {"A0": A_B, "kR": np.zeros((n, n)), "BK": B_B @ K_B, "E": 1.0, "h2": h * h, "gamma": 1.0}
    return margin_test(program, values)


def test_benchmark_certified_period_is_below_the_true_limit():
    radii = spectral_radii([A_B], B_B, K_B, periods=np.linspace(0.01, 2.0, 400))[0]
    true_limit = np.linspace(0.01, 2.0, 400)[np.argmax(radii >= 1.0)]
    assert 1.70 < true_limit < 1.75
    h_cert, _, tests = largest_feasible(_analysis, 0.1, 2.0, tol=0.01, split="midpoint")
    assert 0.8 < h_cert < true_limit
    assert _analysis(true_limit)[1] is None
    assert tests >= 5


def test_the_lemma_8_and_9_programs_carry_their_solver_options():
    B, D = EtExamplePlant.B, EtExamplePlant.D
    for program in (Lemma8Check(B, D, 1).program, Lemma9Problem(B, D, 1).program):
        assert program.options == {"CLARABEL": dict(OPTIONS["CLARABEL"])}
