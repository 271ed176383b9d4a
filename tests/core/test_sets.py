"""Ellipsoids and polytopes: exact tests checked against sampling (hypothesis)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ccbook.core.sets import Ellipsoid, Polytope
from ccbook.errors import InvalidInput, describe
from ccbook.lmi._inscribed import inscribed_ellipsoid

finite = st.integers(-20, 20).map(lambda v: v / 10)  # no subnormal or huge entries


@st.composite
def spd(draw, n=None):
    n = draw(st.integers(1, 4)) if n is None else n
    M = draw(arrays(float, (n, n), elements=finite))
    eps = draw(st.floats(0.05, 2.0))
    return M @ M.T + eps * np.eye(n)


@st.composite
def ellipsoids(draw, n=None, centered=False):
    P = draw(spd(n))
    c = (
        None
        if centered
        else draw(arrays(float, P.shape[0], elements=st.integers(-10, 10).map(lambda v: v / 10)))
    )
    return Ellipsoid(P, c)


def test_contains_matches_definition_by_sampling(rng):
    for _ in range(20):
        n = int(rng.integers(1, 5))
        M = rng.normal(size=(n, n))
        E = Ellipsoid(M @ M.T + 0.1 * np.eye(n), rng.normal(size=n))
        u = rng.normal(size=(500, n))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        r = rng.uniform(0, 2, size=500)
        r = r[np.abs(r - 1) > 1e-6]
        pts = E.center + E._map_unit(u[: r.size] * r[:, None])
        np.testing.assert_array_equal(E.contains(pts), r <= 1)
        assert E.contains(E.center)


@given(ellipsoids(), st.data())
def test_projection_is_the_shadow(E, data):
    if E.n < 2:
        return
    k = data.draw(st.integers(1, E.n - 1))
    coords = sorted(data.draw(st.permutations(range(E.n)))[:k])
    proj = E.project(coords)
    others = [i for i in range(E.n) if i not in coords]
    # Schur complement form of section 3.3
    P = E.P
    schur = P[np.ix_(coords, coords)] - P[np.ix_(coords, others)] @ np.linalg.solve(
        P[np.ix_(others, others)], P[np.ix_(others, coords)]
    )
    np.testing.assert_allclose(proj.P, schur, rtol=1e-7, atol=1e-9)
    # every point of E projects into the projection
    rng = np.random.default_rng(0)
    inside = E.center + E._map_unit(rng.uniform(-1, 1, (200, E.n)) / np.sqrt(E.n))
    assert np.all(proj.contains(inside[:, coords], tol=1e-9))
    # every boundary point of the projection is the shadow of a boundary point of E (the lift)
    for x in proj.sample_boundary(rng, 20):
        d = x - E.center[coords]
        z = E.center.copy()
        z[coords] = x
        z[others] += -np.linalg.solve(P[np.ix_(others, others)], P[np.ix_(others, coords)] @ d)
        assert abs(E.level(z) - 1.0) < 1e-7


def test_projection_of_the_thesis_R_differs_from_the_printed_formula():
    R = np.array([[41.4277, 5.1529, -45.8358], [5.1529, 1.9253, -4.9642], [-45.8358, -4.9642, 63.3021]])
    Rp = Ellipsoid(R).project([0, 1]).P
    printed = np.array([[8.2389, 1.5585], [1.5585, 1.5360]])
    np.testing.assert_allclose(Rp, printed, atol=2e-3)  # the printed R_p is the Schur complement
    r21 = R[2, :2]
    wrong = R[:2, :2] - np.outer(r21, r21) * R[2, 2]  # the formula as printed (no inverse)
    assert np.max(np.abs(wrong - printed)) > 100


@given(ellipsoids(), st.integers(1, 6), st.data())
def test_ellipsoid_in_polytope_exact(E, k, data):
    b = data.draw(arrays(float, (k, E.n), elements=finite))
    b = b[np.any(b != 0, axis=1)]
    if b.shape[0] == 0:
        return
    E = Ellipsoid(E.P, np.zeros(E.n) + 0.1 * E.center)
    poly = Polytope(b)
    margins = poly.ellipsoid_margins(E)
    rng = np.random.default_rng(1)
    samples = E.sample_boundary(rng, 400)
    assert np.all(samples @ b.T <= margins + 1e-9)  # margins are upper bounds ...
    worst = int(np.argmax(margins))
    bi = b[worst]
    x_star = E.center + E.inverse @ bi / np.sqrt(bi @ E.inverse @ bi)
    assert abs(E.level(x_star) - 1) < 1e-8  # ... attained on the boundary
    assert abs(bi @ x_star - margins[worst]) < 1e-8
    assert poly.contains_ellipsoid(E) == bool(np.all(margins <= 1))
    if not poly.contains_ellipsoid(E):
        assert not poly.contains(x_star)


def test_thesis_containment_formula_centered():
    R = np.array([[2.0, 0.3], [0.3, 1.0]])
    b = np.array([[0.5, 0.0], [0.0, 0.9]])
    E = Ellipsoid(R)
    np.testing.assert_allclose(
        Polytope(b).ellipsoid_margins(E) ** 2, np.einsum("ij,jk,ik->i", b, np.linalg.inv(R), b)
    )


@given(ellipsoids(n=2), ellipsoids(n=2))
def test_ellipsoid_in_ellipsoid_matches_brute_force(E1, E2):
    exact = E1.max_level_on(E2)
    brute = np.max(E1.level(E2.boundary(4000)))
    assert exact >= brute - 1e-9 * max(1.0, brute)
    assert exact <= brute * (1 + 1e-5) + 1e-9
    assert E1.contains_ellipsoid(E2) == (exact <= 1)


def test_ellipsoid_in_ellipsoid_concentric_and_3d(rng):
    big, small = Ellipsoid(np.eye(3)), Ellipsoid(4 * np.eye(3))
    assert big.contains_ellipsoid(small) and not small.contains_ellipsoid(big)
    assert big.max_level_on(small) == pytest.approx(0.25)
    shifted = Ellipsoid(4 * np.eye(3), [0.6, 0, 0])  # radius 0.5 at distance 0.6: pokes out
    assert not big.contains_ellipsoid(shifted)
    assert big.max_level_on(shifted) == pytest.approx(1.1**2)


def test_boundary_surface_and_volume():
    E = Ellipsoid(np.diag([1 / 4, 1 / 9]), [1.0, -1.0])
    pts = E.boundary(50)
    assert pts.shape == (50, 2)
    np.testing.assert_allclose(E.level(pts), 1.0)
    assert E.volume() == pytest.approx(np.pi * 2 * 3)
    E3 = Ellipsoid(np.diag([1.0, 4.0, 9.0]))
    X, Y, Z = E3.surface(12)
    np.testing.assert_allclose(E3.level(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])), 1.0)
    assert E3.volume() == pytest.approx(4 / 3 * np.pi / 6)
    with pytest.raises(InvalidInput, match="2-D"):
        E3.boundary()


def test_polytope_box_vertices_volume_and_projection():
    box = Polytope.box([1.0, 2.0, 3.0])
    assert box.is_bounded()
    assert box.volume() == pytest.approx(2 * 4 * 6)
    assert box.vertices().shape == (8, 3)
    shadow = box.project([0, 2])
    assert shadow.volume() == pytest.approx(2 * 6)
    square = Polytope.box([1.0, 1.0])
    v = square.vertices()
    assert v.shape == (4, 2)
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    assert area == pytest.approx(4.0)  # positive: counter-clockwise


def test_polytope_random_volume_against_monte_carlo(rng):
    b = rng.normal(size=(7, 2))
    poly = Polytope(b)
    if not poly.is_bounded():
        b = np.vstack([b, np.eye(2), -np.eye(2)])
        poly = Polytope(b)
    v = poly.vertices()
    lo, hi = v.min(axis=0), v.max(axis=0)
    pts = rng.uniform(lo, hi, size=(200_000, 2))
    mc = np.mean(poly.contains(pts)) * np.prod(hi - lo)
    assert poly.volume() == pytest.approx(mc, rel=0.02)
    assert np.all(poly.values(v) <= 1 + 1e-9)
    assert np.all(np.sum(np.abs(poly.values(v) - 1) < 1e-9, axis=1) >= 2)


def test_unbounded_polytope_and_zero_face():
    half = Polytope([[1.0, 0.0]])
    assert not half.is_bounded()
    with pytest.raises(InvalidInput, match="unbounded"):
        half.vertices()
    with_zero = Polytope([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 0.0]])
    assert with_zero.contains([0.5, 0.5, 1e6])
    assert with_zero.project([0, 1]).k == 4
    with pytest.raises(InvalidInput, match="couple"):
        Polytope([[1.0, 1.0]]).project([0])


def test_largest_ellipsoid_in_boxes():
    E = inscribed_ellipsoid(Polytope.box([2.0, 1.0]))
    np.testing.assert_allclose(E.P, np.diag([1 / 4, 1.0]), atol=1e-5)
    F = inscribed_ellipsoid(Polytope.box([3.0, 1.0], lower=[-1.0, -1.0]), centered=False)
    np.testing.assert_allclose(F.center, [1.0, 0.0], atol=1e-5)
    np.testing.assert_allclose(F.P, np.diag([1 / 4, 1.0]), atol=1e-4)
    with pytest.raises(InvalidInput, match="unbounded"):
        inscribed_ellipsoid(Polytope([[1.0, 0.0]]))


@pytest.mark.parametrize(
    "P, center, match",
    [
        ([[1.0, 2.0], [0.0, 1.0]], None, "symmetric"),
        ([[1.0, 0.0], [0.0, -1.0]], None, "positive definite"),
        ([[1.0, np.nan], [np.nan, 1.0]], None, "NaN"),
        ([1.0, 2.0], None, "dimension"),
        ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], None, "square"),
        (np.eye(2), [0.0, 0.0, 1.0], "length 2"),
        (np.eye(2), [np.inf, 0.0], "NaN or infinity"),
    ],
)
def test_ellipsoid_bad_input_names_the_argument(P, center, match):
    with pytest.raises(InvalidInput, match=match) as info:
        Ellipsoid(P, center)
    assert info.value.argument in ("P", "center")


@pytest.mark.parametrize(
    "b, match",
    [(np.zeros((0, 2)), "empty"), ([[np.nan, 1.0]], "NaN"), ([1.0, 2.0], "dimension"), ("abc", "numeric")],
)
def test_polytope_bad_input_names_the_argument(b, match):
    with pytest.raises(InvalidInput, match=match) as info:
        Polytope(b)
    assert info.value.argument == "b"


def test_box_bad_input():
    with pytest.raises(InvalidInput, match="origin"):
        Polytope.box([1.0, -1.0])
    with pytest.raises(InvalidInput, match="shape"):
        Ellipsoid(np.eye(2)).contains(np.zeros(3))


@pytest.mark.parametrize(
    "tol, match",
    [
        ("a", "numeric, not text"),
        (None, "not None"),
        (np.nan, "NaN"),
        (np.inf, "infinity"),
        (True, "boolean"),
    ],
)
def test_a_bad_tol_is_named_with_its_value(tol, match):
    E, box = Ellipsoid(np.eye(2)), Polytope.box([1.0, 1.0])
    calls = (
        lambda: E.contains([0.1, 0.2], tol=tol),
        lambda: E.contains(np.zeros((3, 2)), tol),
        lambda: box.contains([0.1, 0.2], tol=tol),
        lambda: box.contains_ellipsoid(Ellipsoid(4 * np.eye(2)), tol=tol),
        lambda: E.contains_ellipsoid(Ellipsoid(4 * np.eye(2)), tol=tol),
    )
    for call in calls:
        with pytest.raises(InvalidInput, match=match) as info:
            call()
        assert info.value.argument == "tol" and info.value.value is tol
        assert str(info.value).startswith(f"tol = {describe(tol)}: ")


def test_tol_widens_the_level_for_any_real_number():
    E, box, x = Ellipsoid(np.eye(2)), Polytope.box([1.0, 1.0]), [0.8, 0.61]  # level 1.0121, max face 0.8
    assert not E.contains(x) and E.contains(x, tol=0.02) and E.contains(x, tol=np.float64(0.02))
    assert E.contains(x, tol=1) and not E.contains([0.6, 0.6], tol=-0.5)
    assert box.contains(x, tol=0) and not box.contains(x, tol=-0.25)


def test_sets_do_not_alias_caller_arrays():
    P = np.eye(2)
    E = Ellipsoid(P)
    P[0, 0] = 5.0
    assert E.P[0, 0] == 1.0
    with pytest.raises(ValueError):
        E.P[0, 0] = 3.0


def test_ellipsoid_in_ellipsoid_equal_shapes_apart():
    """Equal shapes: the slope of the dual has its root exactly at top + ‖g‖ (a former brentq failure)."""
    E1, E2 = Ellipsoid(np.eye(2), [0.0, 0.0]), Ellipsoid(np.eye(2), [0.3, -0.4])
    assert E1.max_level_on(E2) == pytest.approx((1 + 0.5) ** 2)
    E3 = Ellipsoid(np.diag([1.0, 4.0]), [0.2, 0.0])
    assert E3.max_level_on(E3) == pytest.approx(np.max(E3.level(E3.boundary(4000))), rel=1e-6)
