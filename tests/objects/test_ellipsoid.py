"""Minimum-volume enclosing ellipsoid (synergy_kin.objects.ellipsoid, compiled in
synergy_kin._kernels.mvee*): known answers, optimality, tolerance, degenerate sets.

Reference answers come from independent code written here (SciPy on the dual problem, a dual lower
bound) or from closed forms derived in the comments. Warm starts and the continuity of the axes are
in test_ellipsoid_continuity.py.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from objects_cases import HYPOTHESIS, assert_valid_fit, point_sets, random_rotation, rng
from scipy.optimize import minimize

from synergy_kin.objects import DEGENERATE_RADIUS, THICKNESS_FRACTION, affine_hull, mvee

# --------------------------------------------------------------------------------------------
# Independent references
# --------------------------------------------------------------------------------------------


def covariance(points: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = u @ points
    centred = points - c
    return c, centred.T @ (u[:, None] * centred)


def dual_lower_bound_volume(points: np.ndarray, u: np.ndarray) -> float:
    """Any weights u on the simplex bound the MVEE volume from below (3-D points).

    For an enclosing ellipsoid (x-c)^T H (x-c) <= 1: sum u_i (x_i-c)^T H (x_i-c) <= 1, which is
    >= tr(H S_u); AM-GM on the eigenvalues gives det H <= 3^-3 / det S_u, so
    vol >= 4/3 pi 3^(3/2) sqrt(det S_u).
    """
    _, s = covariance(points, u)
    return 4.0 / 3.0 * math.pi * 3**1.5 * math.sqrt(max(np.linalg.det(s), 0.0))


def slsqp_mvee_volume(points: np.ndarray) -> float:
    """MVEE volume of full-rank 3-D points from SLSQP on the dual max log det problem."""
    pts = np.asarray(points, dtype=float)
    n = len(pts)
    lifted = np.hstack([pts - pts.mean(axis=0), np.ones((n, 1))])

    def negative_logdet(u: np.ndarray) -> tuple[float, np.ndarray]:
        q = lifted.T @ (u[:, None] * lifted)
        sign, value = np.linalg.slogdet(q)
        if sign <= 0:
            return 1e10, np.zeros(n)
        grad = np.einsum("ij,jk,ik->i", lifted, np.linalg.inv(q), lifted)
        return -value, -grad

    res = minimize(
        negative_logdet,
        np.full(n, 1.0 / n),
        jac=True,
        method="SLSQP",
        bounds=[(0.0, 1.0)] * n,
        constraints=[{"type": "eq", "fun": lambda u: u.sum() - 1.0, "jac": lambda u: np.ones(n)}],
        options={"ftol": 1e-15, "maxiter": 500},
    )
    u = np.clip(res.x, 0.0, None)
    u /= u.sum()
    # The dual optimum's ellipsoid {(x-c)^T S^-1 (x-c) <= 3}, enlarged just enough to contain
    # every point, is an upper bound that equals the MVEE at the optimum.
    c, s = covariance(pts, u)
    g = np.einsum("ij,jk,ik->i", pts - c, np.linalg.inv(s), pts - c)
    return 4.0 / 3.0 * math.pi * math.sqrt(np.linalg.det(s) * g.max() ** 3)


# --------------------------------------------------------------------------------------------
# MVEE: known answers
# --------------------------------------------------------------------------------------------


def test_mvee_of_octahedron_vertices_has_the_half_diagonals_as_semi_axes() -> None:
    # Under diag(a, b, c) the points come from +-e_i, whose MVEE is the unit ball: uniform
    # weights give S = I/3 and g_i = 3 = d for every point, the optimality condition. MVEEs are
    # affine equivariant, so the semi-axes are (a, b, c) itself (not sqrt(3) times it).
    half = np.array([0.09, 0.05, 0.02])
    pts = np.vstack([np.diag(half), -np.diag(half)])
    rot, shift = random_rotation(rng(3)), np.array([0.1, 0.2, -0.3])
    fit = mvee(pts @ rot.T + shift)
    np.testing.assert_allclose(fit.semi_axes, half, rtol=1e-9)
    np.testing.assert_allclose(fit.center, shift, atol=1e-12)
    np.testing.assert_allclose(np.abs(rot.T @ fit.axes), np.eye(3), atol=1e-9)
    assert fit.rank == 3


def test_mvee_of_box_vertices_has_sqrt3_half_sides() -> None:
    # Uniform weights: S = diag(h^2), g_i = sum h_j^2 / h_j^2 = 3 = d for every vertex.
    half = np.array([0.06, 0.04, 0.01])
    box = np.array(list(itertools.product([-1.0, 1.0], repeat=3))) * half
    fit = mvee(box + 0.5)
    np.testing.assert_allclose(fit.semi_axes, math.sqrt(3) * half, rtol=1e-9)
    np.testing.assert_allclose(fit.center, [0.5, 0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(np.abs(fit.axes), np.eye(3), atol=1e-9)


def test_mvee_of_regular_tetrahedron_is_its_circumsphere() -> None:
    tet = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]])
    fit = mvee(0.04 * tet)
    np.testing.assert_allclose(fit.semi_axes, 0.04 * math.sqrt(3), rtol=1e-12)
    assert fit.iterations == 0


def test_mvee_of_simplex_matches_the_closed_form() -> None:
    # For d + 1 points the optimum is uniform weights: E = {(x-c)^T S^-1 (x-c) <= d} with c the
    # centroid and S = mean (x-c)(x-c)^T; semi-axes are sqrt(d * eig(S)).
    pts = 0.05 * rng(4).normal(size=(4, 3))
    fit = mvee(pts)
    c = pts.mean(axis=0)
    s = (pts - c).T @ (pts - c) / 4
    np.testing.assert_allclose(fit.center, c, atol=1e-15)
    np.testing.assert_allclose(fit.semi_axes, np.sqrt(3 * np.linalg.eigvalsh(s))[::-1], rtol=1e-10)
    np.testing.assert_allclose(fit.shape_matrix, np.linalg.inv(3 * s), rtol=1e-9)


def test_mvee_ignores_interior_points() -> None:
    gen = rng(6)
    half = np.array([0.08, 0.05, 0.03])
    shell = np.vstack([np.diag(half), -np.diag(half)])
    inner = gen.normal(size=(9, 3))
    inner *= 0.9 * gen.random((9, 1)) / np.linalg.norm(inner, axis=1, keepdims=True)
    pts = np.vstack([shell, inner * half])[gen.permutation(15)]
    fit = mvee(pts, tol=1e-9)
    np.testing.assert_allclose(fit.semi_axes, half, rtol=1e-6)
    np.testing.assert_allclose(fit.center, 0.0, atol=1e-8)
    assert fit.converged and fit.gap <= 1e-9


# --------------------------------------------------------------------------------------------
# MVEE: optimality and tolerance semantics
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [5, 6, 8, 12])
def test_mvee_volume_matches_an_independent_dual_solve(n: int) -> None:
    gen = rng(100 + n)
    for _ in range(5):
        pts = 0.05 * gen.normal(size=(n, 3)) * [1.0, 0.6, 0.3] + [0.2, 0.0, 0.1]
        fit = mvee(pts)
        assert_valid_fit(fit, pts)
        assert fit.converged and fit.rank == 3
        volume = 4.0 / 3.0 * math.pi / math.sqrt(np.linalg.det(fit.shape_matrix))
        assert volume == pytest.approx(fit.volume, rel=1e-9)
        assert volume == pytest.approx(slsqp_mvee_volume(pts), rel=1e-4)


@pytest.mark.parametrize("tol", [1e-2, 1e-4, 1e-6, 1e-9])
def test_mvee_tolerance_means_what_the_docstring_says(tol: float) -> None:
    gen = rng(7)
    for n in (5, 7, 10, 20):
        pts = 0.05 * gen.normal(size=(n, 3))
        fit = mvee(pts, tol=tol)
        assert fit.converged and 0.0 <= fit.gap <= tol * (1 + 1e-9) + 1e-13
        # Recompute max g / d from the returned weights, independently of the module.
        c, s = covariance(pts, fit.weights)
        g = np.einsum("ij,jk,ik->i", pts - c, np.linalg.inv(s), pts - c)
        assert g.max() / 3 - 1 == pytest.approx(fit.gap, abs=1e-9)
        lower = dual_lower_bound_volume(pts, fit.weights)
        assert lower <= fit.volume * (1 + 1e-12)
        assert fit.volume <= (1 + tol) ** 1.5 * lower * (1 + 1e-9)
        np.testing.assert_allclose(fit.center, c, atol=1e-12)


def test_mvee_loose_tolerance_takes_fewer_iterations() -> None:
    pts = 0.05 * rng(8).normal(size=(20, 3))
    loose, tight = mvee(pts, tol=1e-1), mvee(pts, tol=1e-10)
    assert loose.iterations < tight.iterations
    assert loose.volume >= tight.volume * (1 - 1e-12)


@HYPOTHESIS
@given(point_sets)
def test_mvee_property_always_valid(pts) -> None:
    fit = mvee(pts)
    assert_valid_fit(fit, pts)
    assert fit.rank == affine_hull(pts)[2]
    assert fit.converged


@HYPOTHESIS
@given(st.integers(5, 12), st.integers(0, 10**6))
def test_mvee_property_optimal_against_slsqp(n, seed) -> None:
    pts = 0.05 * rng(seed).normal(size=(n, 3))
    fit = mvee(pts)
    assert fit.volume == pytest.approx(slsqp_mvee_volume(pts), rel=1e-4)


def test_mvee_is_permutation_and_rigid_motion_equivariant() -> None:
    gen = rng(9)
    pts = 0.05 * gen.normal(size=(9, 3))
    fit = mvee(pts, tol=1e-10)
    perm = mvee(pts[gen.permutation(9)], tol=1e-10)
    np.testing.assert_allclose(perm.semi_axes, fit.semi_axes, rtol=1e-7)
    np.testing.assert_allclose(perm.center, fit.center, atol=1e-9)
    rot, shift = random_rotation(gen), np.array([0.3, -0.1, 0.05])
    moved = mvee(pts @ rot.T + shift, tol=1e-10)
    np.testing.assert_allclose(moved.semi_axes, fit.semi_axes, rtol=1e-7)
    np.testing.assert_allclose(moved.center, rot @ fit.center + shift, atol=1e-9)
    np.testing.assert_allclose(moved.shape_matrix, rot @ fit.shape_matrix @ rot.T, rtol=1e-6)


# --------------------------------------------------------------------------------------------
# MVEE: degenerate sets
# --------------------------------------------------------------------------------------------


def test_mvee_single_point() -> None:
    fit = mvee([[0.1, 0.2, 0.3]])
    assert_valid_fit(fit, np.array([[0.1, 0.2, 0.3]]))
    assert fit.rank == 0
    np.testing.assert_array_equal(fit.semi_axes, [DEGENERATE_RADIUS] * 3)
    np.testing.assert_array_equal(fit.center, [0.1, 0.2, 0.3])


def test_mvee_coincident_points() -> None:
    pts = np.tile([0.05, -0.02, 0.11], (4, 1))
    fit = mvee(pts)
    assert_valid_fit(fit, pts)
    assert fit.rank == 0


def test_mvee_two_points() -> None:
    a, b = np.array([0.0, 0.0, 0.1]), np.array([0.06, 0.08, 0.1])
    fit = mvee([a, b])
    assert_valid_fit(fit, np.array([a, b]))
    assert fit.rank == 1
    np.testing.assert_allclose(fit.center, (a + b) / 2, atol=1e-15)
    np.testing.assert_allclose(fit.semi_axes, [0.05, 0.005, 0.005], rtol=1e-12)
    assert abs(fit.axes[:, 0] @ (b - a)) == pytest.approx(0.1, rel=1e-12)


def test_mvee_collinear_points_fit_the_segment() -> None:
    direction = np.array([1.0, 2.0, -2.0]) / 3
    ts = np.array([0.01, -0.03, 0.07, 0.02, 0.0, 0.05])
    pts = np.outer(ts, direction) + [0.2, 0.1, 0.0]
    fit = mvee(pts)
    assert_valid_fit(fit, pts)
    assert fit.rank == 1 and fit.iterations == 0
    np.testing.assert_allclose(fit.center, 0.02 * direction + [0.2, 0.1, 0.0], atol=1e-15)
    np.testing.assert_allclose(fit.semi_axes, [0.05, 0.005, 0.005], rtol=1e-12)
    assert abs(fit.axes[:, 0] @ direction) == pytest.approx(1.0, abs=1e-12)


def test_mvee_three_points_are_a_flat_steiner_ellipse() -> None:
    # Equilateral triangle of circumradius R: its MVEE in the plane is the circumcircle.
    radius = 0.06
    angles = np.array([0.0, 2.0, 4.0]) * math.pi / 3
    tri = radius * np.stack([np.cos(angles), np.sin(angles), np.zeros(3)], axis=1)
    rot = random_rotation(rng(11))
    fit = mvee(tri @ rot.T)
    assert_valid_fit(fit, tri @ rot.T)
    assert fit.rank == 2
    np.testing.assert_allclose(fit.semi_axes, [radius, radius, THICKNESS_FRACTION * radius])
    assert abs(fit.axes[:, 2] @ rot[:, 2]) == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("offset", [0.0, 1e-15, 1e-12])
def test_mvee_four_coplanar_points_are_flat(offset: float) -> None:
    square = 0.04 * np.array([[1.0, 1.0, 0.0], [1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [-1, -1, 0]])
    square[0, 2] = offset
    rot = random_rotation(rng(12))
    pts = square @ rot.T + [0.1, 0.0, 0.0]
    fit = mvee(pts)
    assert_valid_fit(fit, pts)
    assert fit.rank == 2
    # A square's MVEE is its circumcircle: semi-axes sqrt(2) * half-side.
    expected = 0.04 * math.sqrt(2)
    np.testing.assert_allclose(fit.semi_axes, [expected, expected, 0.1 * expected], rtol=1e-9)
    assert abs(fit.axes[:, 2] @ rot[:, 2]) == pytest.approx(1.0, abs=1e-9)


def test_mvee_thin_but_genuinely_3d_set_is_fitted_in_3d() -> None:
    # 1e-7 m off the plane over 0.08 m: ratio ~1e-6 >> RANK_TOL, so a thin 3-D simplex ellipsoid
    # that still matches the closed form to high relative accuracy on its thin axis.
    pts = 0.04 * np.array([[1.0, 1.0, 0.0], [1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [-1, -1, 0]])
    pts[0, 2] = 1e-7
    fit = mvee(pts)
    assert_valid_fit(fit, pts)
    assert fit.rank == 3
    # Closed form sqrt(d eig(S)) with S = Xc^T Xc / 4, from the SVD of Xc: eig(S) would lose the
    # thin eigenvalue (6e-16 next to 2e-3) to rounding.
    singular = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
    np.testing.assert_allclose(fit.semi_axes, math.sqrt(3) * singular / 2, rtol=1e-7)
    assert fit.semi_axes[2] < 1e-6


def test_mvee_duplicates_do_not_change_the_fit() -> None:
    gen = rng(13)
    base = 0.05 * gen.normal(size=(6, 3))
    with_dupes = np.vstack([base, base[[0, 2, 2]]])
    a, b = mvee(base, tol=1e-10), mvee(with_dupes, tol=1e-10)
    assert_valid_fit(b, with_dupes)
    np.testing.assert_allclose(b.semi_axes, a.semi_axes, rtol=1e-7)
    np.testing.assert_allclose(b.center, a.center, atol=1e-9)
    tri = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.1, 0.0, 0.0]])
    fit = mvee(tri)
    assert_valid_fit(fit, tri)
    assert fit.rank == 2


@pytest.mark.parametrize("fraction", [0.05, THICKNESS_FRACTION, 1.0])
def test_mvee_missing_axes_get_the_thickness_fraction(fraction: float) -> None:
    pts = 0.05 * rng(14).normal(size=(5, 3))
    pts[:, 2] = 0.01  # a plane z = const
    fit = mvee(pts, thickness_fraction=fraction)
    assert fit.rank == 2
    normal = int(np.argmax(np.abs(fit.axes[2])))
    assert normal == 2 and abs(fit.axes[2, 2]) == pytest.approx(1.0, abs=1e-12)
    assert fit.semi_axes[2] == pytest.approx(fraction * fit.semi_axes[1], rel=1e-12)
    line = mvee(pts[:2], thickness_fraction=fraction)
    np.testing.assert_allclose(line.semi_axes[1:], fraction * line.semi_axes[0], rtol=1e-12)


def test_mvee_fit_is_frozen_and_read_only() -> None:
    fit = mvee(0.05 * rng(15).normal(size=(5, 3)))
    with pytest.raises(AttributeError):
        fit.rank = 2  # type: ignore[misc]
    with pytest.raises(ValueError):
        fit.semi_axes[0] = 1.0


@pytest.mark.parametrize("n", [3, 4, 5, 6, 12])
def test_mvee_arrays_cannot_be_made_writeable(n: int) -> None:
    pts = 0.05 * rng(40 + n).normal(size=(n, 3))
    fit = mvee(pts)
    again = mvee(pts, previous=fit)
    for arr in (fit.center, fit.semi_axes, fit.axes, fit.weights, again.axes, again.weights):
        with pytest.raises(ValueError):
            arr[...] = 0.0
        with pytest.raises(ValueError):
            arr.flags.writeable = True
    assert fit.axes.flags.c_contiguous and fit.axes.shape == (3, 3)


@pytest.mark.parametrize(
    ("d", "offset"), [(3, 0.0), (3, 1e3), (2, 0.0), (2, 1e3), (1, 0.0), (1, 1e3)]
)
def test_mvee_of_d_plus_2_points_is_solved_directly(d: int, offset: float) -> None:
    # n = d + 2 points have one affine dependency, and the optimal weights follow from it and one
    # scalar equation: no Newton iterations, and the optimum to rounding. The reference appends
    # a duplicate point (which changes nothing, see the test above) so that the iterative solver
    # runs, at a tight tolerance.
    gen = rng(41 + d)
    frame = random_rotation(gen)
    simplex = full = 0
    for _ in range(40):
        pts = 0.05 * gen.normal(size=(d + 2, 3))
        pts[:, d:] = 0.0
        pts = pts @ frame.T + offset
        fit = mvee(pts, tol=1e-9)
        ref = mvee(np.vstack([pts, pts[:1]]), tol=1e-12)
        assert_valid_fit(fit, pts)
        assert fit.rank == ref.rank == d
        assert fit.iterations == 0 and fit.converged and abs(fit.gap) <= 1e-12
        assert fit.volume == pytest.approx(ref.volume, rel=1e-9)
        np.testing.assert_allclose(fit.center, ref.center, atol=1e-9 * fit.semi_axes[0])
        np.testing.assert_allclose(fit.semi_axes, ref.semi_axes, rtol=1e-6)
        simplex += int(np.count_nonzero(fit.weights) == d + 1)
        full += int(np.count_nonzero(fit.weights) == d + 2)
    # Both kinds of optimum occur: a point inside the simplex of the others, or all on the
    # boundary (not for d = 1, where the middle point is always inside).
    assert simplex > 0 and (full > 0 or d == 1)
