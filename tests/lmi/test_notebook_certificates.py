"""The "no design" claims of notebooks 03, 05, 06 and A rest on Farkas certificates checked with numpy.

Each claim is re-made here as the notebook makes it: the solve fails, and the compiled problem (its
Parameters at that solve) has a certificate that passes :func:`ccbook.lmi._farkas.infeasibility_certificate`'s
numpy check. Beside each, a feasible neighbour of the same problem must have none, so the check can fail.
"""

import pytest

from ccbook import EtExamplePlant, InfeasibleDesign, Lemma7Problem, Polytope, et_example_lpv, get_case
from ccbook.lmi._farkas import infeasibility_certificate
from ccbook.methods.ism._theorem1 import Theorem1Problem
from ccbook.thesis import ch8

A0, B, D = EtExamplePlant.A0, EtExamplePlant.B, EtExamplePlant.D
X0 = (-1.2, 0.45)


def _lemma7(w_max, p_ratio, gamma, scale=1.0):
    """The valid Lemma 7 on the thesis's box, solved at ``w_max``; returns (solved, its compiled problem)."""
    problem = Lemma7Problem(A0, B, D, polytope=Polytope.box([2.0, 1.0]), vertices=4)
    vertices = et_example_lpv((2.0 * scale, scale)).vertex_systems()
    try:
        problem.solve(
            vertices, 2.0, w_max, gamma=gamma, delta=0.4486, p_ratio=p_ratio, x_bar=(2 * scale, scale), x0=X0
        )
        solved = True
    except InfeasibleDesign:
        solved = False
    return solved, problem.program.problem


def test_lemma7_at_the_thesis_data_has_a_certificate_and_a_feasible_setting_has_none():
    solved, problem = _lemma7(0.4, 2.0, 0.2)
    cert = infeasibility_certificate(problem)
    assert not solved and cert.proof and cert.b_dot_z < 0 and cert.radius > 1e6
    solved, problem = _lemma7(0.1, 1.5, 0.3, scale=0.65)  # a point of notebook 05's map with a design
    assert solved and not infeasibility_certificate(problem).proof


def test_omr_theta_at_gamma_100_with_z0_has_a_certificate_and_without_z0_none():
    case = get_case("omr")
    params = case.parse({})
    d, data = case.designer(params, "theta", "valid"), case.group_data(params, "theta")
    free = Theorem1Problem(
        *case.model.subsystem("theta"),
        polytope=d.polytope,
        uncertainty=(d.aem.E, d.aem.Fu),
        through_z0=False,
        name="omr-theta-free-z0",
    )
    args = (data["u_max"], data["w_bar"], data["delta_bar"])
    kw = dict(r=data["r"], alpha=data["alpha"], gamma=100.0, split=params["split"], u_Imax=data["u_Imax"])
    with pytest.raises(InfeasibleDesign):
        d.solve(*args, z0=data["z0"], **kw)
    cert = infeasibility_certificate(d.aem.program.problem)
    assert cert.proof and cert.radius > 1e6
    assert free.solve(*args, **kw).certified
    assert not infeasibility_certificate(free.aem.program.problem).proof


def test_et_example_input_bound_at_the_defaults_has_a_certificate():
    case = get_case("et-example")
    params = case.parse({})
    with pytest.raises(InfeasibleDesign):
        case.design(dict(params, input_bound=True))
    problem = case.problem(case.parse(dict(params, input_bound=True)), "valid").lemma7.program.problem
    assert infeasibility_certificate(problem).proof
    case.design(params)  # the defaults without the bound have a design, so no certificate
    assert not infeasibility_certificate(case.problem(params, "valid").lemma7.program.problem).proof


def test_umr_et_lemma7_at_the_thesis_data_has_a_certificate():
    case = get_case("umr-et")
    params = case.parse({})
    thesis = dict(params, d_max=ch8.DATA["d_max"], pose0=ch8.DATA["pose0"], e1_bar=1.8)
    assert case.lemma_certificate(thesis).proof
    assert not case.lemma_certificate(params).proof


def test_omr_printed_form_with_the_uncertainty_term_has_a_certificate_for_xy():
    case = get_case("omr")
    printed = case.parse({"form": "thesis"})
    with pytest.raises(InfeasibleDesign, match="omr-xy"):
        case.design(printed)
    assert infeasibility_certificate(case.designer(printed, "xy", "thesis").aem.program.problem).proof
    params = case.parse({})
    assert case.design(params).certified
    assert not infeasibility_certificate(case.designer(params, "xy", "valid").aem.program.problem).proof


def test_ip_example_printed_alpha_has_a_certificate_and_the_printed_default_none():
    """Notebook 04: the printed α = 10⁴ leaves the thesis form of Lemma 6 without a solution."""
    case = get_case("ip-example")
    printed_alpha = case.parse({"form": "thesis", "alpha": 1e4})
    with pytest.raises(InfeasibleDesign):
        case.design(printed_alpha)
    cert = infeasibility_certificate(case.problem(printed_alpha, "thesis").program.problem)
    assert cert.proof and cert.b_dot_z < 0 and cert.radius > 1e6
    default = case.parse({"form": "thesis"})
    assert case.design(default).feasible
    assert not infeasibility_certificate(case.problem(default, "thesis").program.problem).proof
