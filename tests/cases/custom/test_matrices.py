"""``from_matrices``: the chapter 2, 3 and 5 methods on a plant of one's own (issue 13, "Your own plant")."""

import numpy as np
import pytest

from ccbook import falsify, from_matrices, get_case
from ccbook.errors import InvalidInput
from ccbook.sim.plants import LinearPlant

# A geared DC motor: angle, angular speed; ω̇ = −ω/τ + (k/τ) V with τ = 0.5 s, k = 0.5 rad/s per V.
A = np.array([[0.0, 1.0], [0.0, -2.0]])
B = np.array([[0.0], [1.0]])
BOX = (1.5, 1.5)
EXTRA = {
    "saturation": {},
    "ism": {"C": [[1.0, 0.0]], "w_bar": 0.5, "r": 0.3},
    "sampled": {"w_bar": 0.2},
}


def motor(method, **kw):
    return from_matrices(method, A=A, B=B, box=BOX, u_max=6.0, t_final=2.0, **{**EXTRA[method], **kw})


@pytest.mark.parametrize("method", sorted(EXTRA))
def test_each_method_designs_simulates_and_falsifies(method):
    case = motor(method)
    assert case.name == f"custom-{method}"
    params = case.parse()
    assert params["u_max"] == 6.0 and tuple(params["x_bar"][:2]) == BOX
    design = case.design(params)
    assert design.certified, design.failures()
    traj, out = case.simulate(params, design=design)
    assert not out["diverged"] and out["max_constraint"] <= 1.0
    assert np.max(np.abs(traj.u)) <= 6.0 + 1e-9
    report = falsify(case, runs=8, seed=1)
    assert sum(report["violations"].values()) == 0, report["violations"]


def test_the_thesis_matrices_give_the_saturation_demo_design():
    thesis = get_case("saturation-demo")
    mine = from_matrices(
        "saturation", A=[[0, 1], [1, 0]], B=[[0], [1]], box=(2.0, 2.0), u_max=1.0, x0=(0.5, 0.0)
    )
    for u in (1.0, 1.3):
        a = thesis.design(thesis.parse({"u_max": u}))
        b = mine.design(mine.parse({"u_max": u}))
        for key in ("K", "R"):
            np.testing.assert_allclose(b.matrices[key], a.matrices[key], rtol=1e-6, atol=1e-9)
    assert mine.param("u_max").slider == thesis.param("u_max").slider


def test_defaults_and_sliders_follow_the_arguments():
    case = motor("ism", w_bar=1.0, r=0.4)
    p = case.parse()
    assert (p["w_bar"], p["r"], p["w_amp"], p["w_bias"]) == (1.0, 0.4, 0.5, 0.5)
    assert p["z0"] == (0.375, 0.0, 0.0) and p["x_bar"] == (1.5, 1.5, 1.5)
    lo, hi, _ = case.param("u_max").slider
    assert lo < 6.0 < hi
    assert "delta_p" not in [q.name for q in case.params] and case.forms == ("valid",)
    grid = case.explore_map
    assert grid["x"] == "u_max" and grid["x_values"][0] == lo and grid["x_values"][-1] == hi


def test_a_given_rhs_is_what_is_simulated():
    linear = LinearPlant(A, B, u_max=6.0)
    calls = []

    def rhs(t, x, u, w):
        calls.append(t)
        return linear(t, x, u, w)

    mine, plain = motor("saturation", rhs=rhs), motor("saturation")
    params = plain.parse()
    design = plain.design(params)
    traj_rhs, _ = mine.simulate(params, design=design)
    traj_lin, _ = plain.simulate(params, design=design)
    assert calls and np.allclose(traj_rhs.x, traj_lin.x)
    friction = motor("ism", rhs=lambda t, x, u, w: (x[1], -2.0 * x[1] - 0.2 * np.tanh(x[1]) + u[0] + w[0]))
    traj, out = friction.simulate(friction.parse())
    assert not out["diverged"] and not np.allclose(
        traj.x[:, 0], motor("ism").simulate(friction.parse())[0].x[:, 0]
    )


def test_a_sampled_case_on_ones_own_f_is_falsified_in_plain_python():
    """The harness steps the reader's f as it is (plain Python): the same attack as on the linear plant."""
    linear = LinearPlant(A, B, B)
    mine, plain = motor("sampled", rhs=lambda t, x, u, w: linear(t, x, u, w)), motor("sampled")
    own, lin = falsify(mine, runs=6, seed=1), falsify(plain, runs=6, seed=1)
    assert own["runs"] == lin["runs"] == 6 and sum(own["violations"].values()) == 0
    for kind in ("level", "state", "input", "h_min"):
        assert own["engine"]["worst"][kind]["excess"] == pytest.approx(lin["engine"]["worst"][kind]["excess"])


def test_explore_pieces_render_for_each_method():
    from ccbook.views import plotting

    for method in sorted(EXTRA):
        case = motor(method)
        params = case.parse()
        fig = plotting.agg_figure(figsize=(10, 4))
        status = case.explore_render(case.explore_figure(fig, params), case.explore_compute(params))
        assert "K = (" in status


GOOD = {"A": A, "B": B, "box": BOX, "u_max": 6.0}
BAD = [
    ("saturation", {"A": [[1.0, 0.0], [0.0, 1.0]], "B": [[1.0], [1.0]]}, "(A, B)"),
    ("saturation", {"B": np.ones((3, 1))}, "B"),
    ("saturation", {"A": np.ones((2, 3))}, "A"),
    ("saturation", {"A": [[0.0, np.nan], [0.0, -2.0]]}, "A"),
    ("saturation", {"box": (np.inf, 1.0)}, "box"),
    ("saturation", {"box": (1.0, -1.0)}, "box"),
    ("saturation", {"box": (1.0, 1.0, 1.0)}, "box"),
    ("saturation", {"u_max": -1.0}, "u_max"),
    ("saturation", {"u_max": np.nan}, "u_max"),
    ("saturation", {"w_bar": 0.5}, "w_bar"),
    ("saturation", {"x0": (2.0, 0.0)}, "x0"),
    ("saturation", {"rhs": 3.0}, "rhs"),
    ("saturation", {"h_mni": 0.1}, "key"),
    ("pid", {}, "method"),
    ("ism", {"w_bar": -1.0, "C": [[1.0, 0.0]]}, "w_bar"),
    ("ism", {}, "C"),
    ("ism", {"C": [[1.0, 0.0, 0.0]]}, "C"),
    ("ism", {"C": [[1.0, 0.0]], "B": np.eye(2)}, "B"),
    ("ism", {"C": [[1.0, 0.0]], "D": np.ones((3, 1))}, "D"),
    ("ism", {"C": [[1.0, 0.0]], "r": 5.0}, "r"),
    ("sampled", {"w_bar": 0.0}, "w_bar"),
    ("sampled", {"A": np.eye(3, k=1), "B": np.eye(3)[:, [2]], "box": (1.0, 1.0, 1.0), "w_bar": 0.1}, "A"),
    ("sampled", {"A": [[-1.0, -1.0], [0.0, -1.0]], "w_bar": 0.1}, "(A0, B)"),
]


@pytest.mark.parametrize("method, change, argument", BAD)
def test_bad_input_names_the_argument(method, change, argument):
    with pytest.raises(InvalidInput) as err:
        from_matrices(method, **{**GOOD, **change})
    assert err.value.argument == argument
    assert err.value.problem
