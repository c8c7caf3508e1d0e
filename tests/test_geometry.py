"""Tests of synergy_kin.objects.enclosing: enclosing spheres and minimum-volume ellipsoids.

Reference answers come from independent code written here (brute force over supports, SciPy
optimisers on the primal and dual problems) or from closed forms derived in the comments.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.optimize import minimize

from synergy_kin._kernels import sphere as sphere_kernel
from synergy_kin.errors import GeometryError
from synergy_kin.objects import (
    DEGENERATE_RADIUS,
    RANK_TOL,
    THICKNESS_FRACTION,
    EllipsoidFit,
    affine_hull,
    ellipsoid_contains,
    min_enclosing_sphere,
    min_enclosing_sphere_warm,
    mvee,
)

HYPOTHESIS = settings(max_examples=60, deadline=None, derandomize=True)


def rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def random_rotation(gen: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(gen.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


# Point sets shaped like a hand's fingertips: a few points, 0.02-0.2 m apart, away from the origin.
point_sets = st.integers(min_value=1, max_value=9).flatmap(
    lambda n: arrays(
        np.float64,
        (n, 3),
        elements=st.floats(-0.1, 0.1, allow_nan=False, allow_infinity=False, width=64),
    )
)


# --------------------------------------------------------------------------------------------
# Independent references
# --------------------------------------------------------------------------------------------


def brute_force_sphere(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Smallest enclosing sphere by trying every 1-4 point support (O(n^5), tiny n only)."""
    origin = np.asarray(points, dtype=float)[0]
    pts = np.asarray(points, dtype=float) - origin  # no large offsets in the small solves
    best_c, best_r = pts[0], math.inf
    for k in range(1, min(4, len(pts)) + 1):
        for idx in itertools.combinations(range(len(pts)), k):
            sub = pts[list(idx)]
            # Centre c = p0 + A lam in the subset's affine hull, equidistant from the subset.
            a = (sub[1:] - sub[0]).T
            if k == 1:
                c = sub[0]
            else:
                gram = a.T @ a
                if np.linalg.matrix_rank(gram, tol=1e-10 * np.trace(gram)) < k - 1:
                    continue
                lam = np.linalg.solve(gram, 0.5 * np.diag(gram))
                c = sub[0] + a @ lam
            r = float(np.max(np.linalg.norm(pts - c, axis=1)))
            r_support = float(np.linalg.norm(sub[0] - c))
            if r <= r_support * (1 + 1e-9) and r < best_r:
                best_c, best_r = c, r
    return best_c + origin, best_r


def minimax_radius(points: np.ndarray, starts: int = 4) -> float:
    """Upper bound on the minimum radius by Nelder-Mead on max distance from several starts."""
    pts = np.asarray(points, dtype=float)
    gen = rng(99)

    def worst(c: np.ndarray) -> float:
        return float(np.max(np.linalg.norm(pts - c, axis=1)))

    best = math.inf
    for _ in range(starts):
        x0 = pts.mean(axis=0) + 0.01 * gen.normal(size=3)
        res = minimize(
            worst,
            x0,
            method="Nelder-Mead",
            options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 4000},
        )
        best = min(best, res.fun)
    return best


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


def assert_valid_fit(fit: EllipsoidFit, points: np.ndarray) -> None:
    assert np.all(np.isfinite(fit.center)) and np.all(np.isfinite(fit.axes))
    assert np.all(np.isfinite(fit.semi_axes)) and np.all(fit.semi_axes > 0)
    np.testing.assert_allclose(fit.axes.T @ fit.axes, np.eye(3), atol=1e-12)
    assert np.linalg.det(fit.axes) == pytest.approx(1.0, abs=1e-12)
    # exactly: the fit is enlarged until its own containment test passes to the last bit
    assert np.all(ellipsoid_contains(fit, points) <= 1.0)
    assert fit.weights.shape == (len(points),)
    assert np.all(fit.weights >= 0) and fit.weights.sum() == pytest.approx(1.0)


# --------------------------------------------------------------------------------------------
# Minimum enclosing sphere
# --------------------------------------------------------------------------------------------


def test_sphere_single_point_has_zero_radius() -> None:
    centre, radius = min_enclosing_sphere([[0.1, -0.2, 0.3]])
    np.testing.assert_array_equal(centre, [0.1, -0.2, 0.3])
    assert radius == 0.0


def test_sphere_of_coincident_points_is_the_point() -> None:
    p = np.array([0.12, 0.05, -0.07])
    centre, radius = min_enclosing_sphere(np.tile(p, (5, 1)))
    np.testing.assert_allclose(centre, p, atol=1e-15)
    assert radius <= 1e-15


def test_sphere_of_two_points_is_centred_at_the_midpoint() -> None:
    a, b = np.array([0.0, 0.01, 0.02]), np.array([0.1, -0.05, 0.04])
    centre, radius = min_enclosing_sphere([a, b])
    np.testing.assert_allclose(centre, (a + b) / 2, atol=1e-15)
    assert radius == pytest.approx(np.linalg.norm(b - a) / 2, rel=1e-14)


def test_sphere_of_equilateral_triangle_is_its_circumcircle() -> None:
    side = 0.07
    tri = side * np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, math.sqrt(3) / 2, 0.0]])
    tri = tri @ random_rotation(rng(1)).T + [0.3, 0.1, -0.2]
    centre, radius = min_enclosing_sphere(tri)
    np.testing.assert_allclose(centre, tri.mean(axis=0), atol=1e-15)
    assert radius == pytest.approx(side / math.sqrt(3), rel=1e-13)


def test_sphere_of_obtuse_triangle_is_on_its_longest_side() -> None:
    tri = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.05, 0.01, 0.0]])
    centre, radius = min_enclosing_sphere(tri)
    np.testing.assert_allclose(centre, [0.05, 0.0, 0.0], atol=1e-15)
    assert radius == pytest.approx(0.05, rel=1e-14)


def test_sphere_of_regular_tetrahedron_has_radius_edge_sqrt_3_8() -> None:
    tet = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]])
    edge = 0.05
    tet = tet * edge / (2 * math.sqrt(2))  # the cube-corner tetrahedron has edge 2 sqrt(2)
    tet = tet @ random_rotation(rng(2)).T + [0.0, 0.2, 0.1]
    centre, radius = min_enclosing_sphere(tet)
    np.testing.assert_allclose(centre, tet.mean(axis=0), atol=1e-15)
    assert radius == pytest.approx(edge * math.sqrt(3 / 8), rel=1e-13)


def test_sphere_of_cube_vertices_and_collinear_points() -> None:
    cube = 0.03 * np.array(list(itertools.product([-1.0, 1.0], repeat=3))) + 0.1
    centre, radius = min_enclosing_sphere(cube)
    np.testing.assert_allclose(centre, [0.1, 0.1, 0.1], atol=1e-15)
    assert radius == pytest.approx(0.03 * math.sqrt(3), rel=1e-13)
    line = np.outer([0.3, -0.2, 0.9, 0.0, 0.5], [0.1, 0.02, -0.05]) + [0.01, 0.02, 0.03]
    centre, radius = min_enclosing_sphere(line)
    np.testing.assert_allclose(centre, (line[1] + line[2]) / 2, atol=1e-15)
    assert radius == pytest.approx(np.linalg.norm(line[2] - line[1]) / 2, rel=1e-13)


@pytest.mark.parametrize("n", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("kind", ["general", "coplanar", "collinear", "cospherical", "dupes"])
def test_sphere_matches_brute_force(n: int, kind: str) -> None:
    gen = rng(10 * n + len(kind))
    for _ in range(8):
        pts = 0.05 * gen.normal(size=(n, 3))
        if kind == "coplanar":
            pts[:, 2] = 0.0
            pts = pts @ random_rotation(gen).T
        elif kind == "collinear":
            pts = np.outer(gen.normal(size=n), gen.normal(size=3))
        elif kind == "cospherical":
            pts /= np.linalg.norm(pts, axis=1, keepdims=True) / 0.08
        elif kind == "dupes":
            pts[n // 2 :] = pts[: n - n // 2]
        pts += [0.3, -0.1, 0.2]
        centre, radius = min_enclosing_sphere(pts)
        ref_centre, ref_radius = brute_force_sphere(pts)
        assert np.all(np.linalg.norm(pts - centre, axis=1) <= radius * (1 + 1e-9))
        assert radius == pytest.approx(ref_radius, rel=1e-9)
        np.testing.assert_allclose(centre, ref_centre, atol=1e-8 * ref_radius)


@pytest.mark.parametrize("excess", [1e-6, 1e-9])
def test_sphere_point_barely_outside_is_not_ignored(excess: float) -> None:
    # A triangle's circumcircle plus a point just outside it: the ball must move and grow a bit.
    angles = np.array([0.0, 2.0, 4.0, 1.0]) * math.pi / 3
    radii = 0.05 * np.array([1.0, 1.0, 1.0, 1.0 + excess])
    pts = np.stack([radii * np.cos(angles), radii * np.sin(angles), np.zeros(4)], axis=1)
    centre, radius = min_enclosing_sphere(pts)
    _, ref_radius = brute_force_sphere(pts)
    assert radius == pytest.approx(ref_radius, rel=1e-11)
    assert 0.05 < radius < 0.05 * (1 + excess)


@pytest.mark.parametrize("n", [10, 20, 40])
def test_sphere_is_not_beaten_by_a_numerical_minimax(n: int) -> None:
    gen = rng(n)
    for _ in range(3):
        pts = 0.05 * gen.normal(size=(n, 3)) * [1.0, 0.5, 0.2]
        centre, radius = min_enclosing_sphere(pts)
        assert np.all(np.linalg.norm(pts - centre, axis=1) <= radius * (1 + 1e-9))
        assert radius <= minimax_radius(pts) * (1 + 1e-9)
        # Optimality certificate: the centre lies in the convex hull of the boundary points.
        on_boundary = pts[np.linalg.norm(pts - centre, axis=1) >= radius * (1 - 1e-9)]
        res = minimize(
            lambda w, b=on_boundary, c=centre: float(np.sum((w @ b - c) ** 2)),
            np.full(len(on_boundary), 1.0 / len(on_boundary)),
            method="SLSQP",
            bounds=[(0.0, 1.0)] * len(on_boundary),
            constraints=[{"type": "eq", "fun": lambda w: w.sum() - 1.0}],
            options={"ftol": 1e-20, "maxiter": 500},
        )
        assert math.sqrt(res.fun) <= 1e-6 * radius


@HYPOTHESIS
@given(point_sets, st.randoms(use_true_random=False))
def test_sphere_property_contains_optimal_and_permutation_invariant(pts, random) -> None:
    centre, radius = min_enclosing_sphere(pts)
    dist = np.linalg.norm(pts - centre, axis=1)
    assert np.all(dist <= radius * (1 + 1e-9) + 1e-15)
    if len(pts) <= 6:
        _, ref_radius = brute_force_sphere(pts)
        assert radius == pytest.approx(ref_radius, rel=1e-9, abs=1e-14)
    order = list(range(len(pts)))
    random.shuffle(order)
    centre2, radius2 = min_enclosing_sphere(pts[order])
    assert radius2 == pytest.approx(radius, rel=1e-9, abs=1e-14)
    np.testing.assert_allclose(centre2, centre, atol=1e-8 * radius + 1e-14)


def test_sphere_is_deterministic_and_translation_equivariant() -> None:
    pts = 0.05 * rng(5).normal(size=(7, 3))
    first = min_enclosing_sphere(pts)
    again = min_enclosing_sphere(pts)
    np.testing.assert_array_equal(first[0], again[0])
    assert first[1] == again[1]
    shifted = min_enclosing_sphere(pts + [10.0, -3.0, 2.0])
    np.testing.assert_allclose(shifted[0], first[0] + [10.0, -3.0, 2.0], atol=1e-12)
    assert shifted[1] == pytest.approx(first[1], rel=1e-9)


def sphere_motion(n: int, steps: int, seed: int) -> list[np.ndarray]:
    """Points rotating, translating and deforming smoothly, ~0.2% of their size per step."""
    gen = rng(seed)
    base = 0.05 * gen.normal(size=(n, 3))
    wobble = 0.01 * gen.normal(size=(n, 3))
    out = []
    for k in range(steps):
        t = 0.02 * k
        out.append((base + wobble * math.sin(3 * t)) @ rot_z(t).T @ rot_x(0.5 * t).T + [0.1, t, 0])
    return out


@pytest.mark.parametrize(("n", "seed"), [(3, 30), (4, 31), (5, 32), (5, 33), (8, 34), (20, 35)])
def test_sphere_warm_start_gives_the_cold_sphere_bit_for_bit(n: int, seed: int) -> None:
    support = None
    changes = 0
    for pts in sphere_motion(n, 150, seed):
        centre, radius, new_support = min_enclosing_sphere_warm(pts, support)
        # the kernel reports whether it accepted the hinted support without searching again
        hint = np.array(support if support is not None else (), dtype=np.int64)
        accepted = sphere_kernel.enclosing_ball(np.ascontiguousarray(pts), hint)[3]
        cold_centre, cold_radius, cold_support = min_enclosing_sphere_warm(pts)
        plain_centre, plain_radius = min_enclosing_sphere(pts)
        np.testing.assert_array_equal(centre, cold_centre)
        np.testing.assert_array_equal(centre, plain_centre)
        assert radius == cold_radius == plain_radius
        assert new_support == cold_support
        # The support is the set of points on the sphere, 1-4 of them, in index order.
        assert 1 <= len(new_support) <= 4 and list(new_support) == sorted(set(new_support))
        dist = np.linalg.norm(pts - centre, axis=1)
        np.testing.assert_allclose(dist[list(new_support)], radius, rtol=1e-9)
        assert np.all(dist <= radius * (1 + 1e-12))
        if support is not None and new_support == support:
            assert accepted  # a still-valid support is accepted without Welzl
        changes += support is not None and new_support != support
        support = new_support
    assert changes <= 15  # the support mostly carries over along a motion


def test_sphere_warm_start_with_a_stale_support_falls_back_to_welzl() -> None:
    gen = rng(36)
    for _ in range(50):
        pts = 0.05 * gen.normal(size=(6, 3))
        _, _, support = min_enclosing_sphere_warm(pts)
        interior = [i for i in range(6) if i not in support]
        # Stale hints: interior points (their ball leaves points outside), a subset of the
        # support (too small a ball), a superset (a centre outside the hull is rejected).
        hints = [interior[:2], interior[:3], support[:1], support[:-1], support + (interior[0],)]
        for hint in hints:
            got = min_enclosing_sphere_warm(pts, hint)
            cold = min_enclosing_sphere_warm(pts)
            np.testing.assert_array_equal(got[0], cold[0])
            assert got[1:] == cold[1:]
        ref_centre, ref_radius = brute_force_sphere(pts)
        assert cold[1] == pytest.approx(ref_radius, rel=1e-9)
        np.testing.assert_allclose(cold[0], ref_centre, atol=1e-8 * ref_radius)


def test_sphere_warm_start_keeps_exactness_on_degenerate_sets() -> None:
    # Cospherical, coplanar and coincident points: several supports are optimal, or none is
    # affinely independent; a warm start must still return the minimum sphere.
    square = 0.04 * np.array([[1.0, 1.0, 0.0], [1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [-1, -1, 0]])
    octahedron = 0.03 * np.vstack([np.eye(3), -np.eye(3)])
    same = np.tile([0.1, 0.2, 0.3], (4, 1))
    for pts, radius in ((square, 0.04 * math.sqrt(2)), (octahedron, 0.03), (same, 0.0)):
        for hint in itertools.chain.from_iterable(
            itertools.combinations(range(len(pts)), k) for k in range(1, 5)
        ):
            centre, got, support = min_enclosing_sphere_warm(pts, hint)
            assert got == pytest.approx(radius, rel=1e-12, abs=1e-15)
            np.testing.assert_allclose(centre, pts.mean(axis=0), atol=1e-15)
            assert np.all(np.linalg.norm(pts - centre, axis=1) <= got * (1 + 1e-12))
            assert 1 <= len(support) <= 4


@pytest.mark.parametrize("hint", [(), (0, 0), (0, 1, 2, 3, 4), (-1,), (7,), [2, 9]])
def test_sphere_warm_start_ignores_hints_that_do_not_fit(hint) -> None:
    pts = 0.05 * rng(37).normal(size=(7, 3))
    got = min_enclosing_sphere_warm(pts, hint)
    cold = min_enclosing_sphere_warm(pts)
    np.testing.assert_array_equal(got[0], cold[0])
    assert got[1:] == cold[1:]


@pytest.mark.parametrize("hint", [(0.5, 1), ["a"], 3, object()])
def test_sphere_warm_start_rejects_hints_that_are_not_indices(hint) -> None:
    with pytest.raises(GeometryError) as info:
        min_enclosing_sphere_warm(np.eye(3), hint)
    assert "\n" not in str(info.value) and ";" in str(info.value)


def test_sphere_warm_start_validates_points_like_the_cold_one() -> None:
    for bad in BAD_POINTS:
        with pytest.raises(GeometryError):
            min_enclosing_sphere_warm(bad, (0,))


# --------------------------------------------------------------------------------------------
# Affine hull
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("pts", "rank"),
    [
        ([[0.1, 0.2, 0.3]], 0),
        ([[0.1, 0.2, 0.3]] * 4, 0),
        ([[0.0, 0.0, 0.0], [0.1, 0.1, 0.0]], 1),
        ([[0.0, 0.0, 0.0], [0.1, 0.1, 0.0], [0.2, 0.2, 0.0], [0.05, 0.05, 0.0]], 1),
        ([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]], 2),
        ([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.1, 0.1, 1e-12]], 2),
        ([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.1, 0.1, 1e-8]], 3),
    ],
)
def test_affine_hull_rank(pts, rank) -> None:
    centroid, basis, got = affine_hull(pts)
    assert got == rank
    assert basis.shape == (3, rank)
    np.testing.assert_allclose(basis.T @ basis, np.eye(rank), atol=1e-12)
    np.testing.assert_allclose(centroid, np.mean(pts, axis=0), atol=1e-15)


@pytest.mark.parametrize(
    ("m", "spread"),
    [(3, (1.0, 1.0, 1.0)), (5, (1.0, 0.3, 1e-6)), (8, (1.0, 1e-9, 1e-12)), (4, (1.0, 1.0, 0.0))],
)
def test_jacobi_svd_matches_lapack(m, spread) -> None:
    # The hull and shape SVDs of the MVEE kernel: sorted singular values as LAPACK's, an
    # orthonormal V, U S V^T = A, and thin directions resolved relative to their own size.
    from synergy_kin._kernels.linalg import svd_columns

    gen = rng(int(m * 10))
    for _ in range(20):
        a = gen.normal(size=(m, 3)) * np.array(spread) @ random_rotation(gen)
        u, s, vt = svd_columns(a)
        assert np.all(np.diff(s) <= 0)
        np.testing.assert_allclose(vt @ vt.T, np.eye(3), atol=1e-14)
        np.testing.assert_allclose((u * s) @ vt, a, atol=1e-14 * s[0])
        np.testing.assert_allclose(s, np.linalg.svd(a, compute_uv=False), atol=1e-14 * s[0])
        # directions the hull keeps (above RANK_TOL): |A v_j| is their singular value, resolved
        # to 1e-6 of its own size (rounding is ~eps s_1, 2e-7 of s_j at the threshold)
        for j in range(3):
            if s[j] > RANK_TOL * s[0]:
                along = np.linalg.norm(a @ vt[j])
                assert abs(s[j] - along) <= 1e-6 * along
    zero = np.zeros((3, 3))
    u, s, vt = svd_columns(zero)
    assert np.all(s == 0) and np.all(u == 0) and np.allclose(vt, np.eye(3))


def test_affine_hull_threshold_is_relative() -> None:
    # Same shape at two scales, thickness ratio 1e-8 (> RANK_TOL) then 1e-10 (< RANK_TOL).
    flat = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    for scale in (0.01, 100.0):
        for ratio, rank in ((1e-8, 3), (1e-10, 2)):
            pts = flat.copy()
            pts[3, 2] = ratio
            assert affine_hull(scale * pts)[2] == rank
            assert affine_hull(scale * pts, rank_tol=1e-12)[2] == 3
    assert 1e-10 < RANK_TOL < 1e-8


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


def test_mvee_warm_start_along_a_motion_of_five_points_matches_cold_fits() -> None:
    sequence = body_frame_sequence(40)
    gen = rng(42)
    tips, noise = gen.permutation(10)[:5], 0.003 * gen.normal(size=(5, 3))
    previous = None
    for pts, _, _ in sequence:
        hand = pts[tips] + noise
        warm = mvee(hand, previous=previous)
        cold = mvee(hand)
        assert_valid_fit(warm, hand)
        assert warm.volume == pytest.approx(cold.volume, rel=1e-6)
        np.testing.assert_allclose(np.sort(warm.semi_axes), np.sort(cold.semi_axes), rtol=1e-6)
        if previous is not None:
            assert np.all(np.einsum("ij,ij->j", warm.axes, previous.axes) > 0)
        previous = warm


# --------------------------------------------------------------------------------------------
# MVEE: warm start and continuity along a motion
# --------------------------------------------------------------------------------------------


def body_frame_sequence(steps: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Points whose MVEE is known at every step: o + R diag(s) (unit-ball shell + interior).

    The first semi-axis shrinks from 0.09 through the second (0.06) to 0.04 while the body
    rotates; crossings fall between samples, never exactly on one.
    """
    gen = rng(16)
    shell = np.vstack([np.eye(3), -np.eye(3)])
    inner = gen.normal(size=(4, 3))
    inner *= 0.8 / np.linalg.norm(inner, axis=1, keepdims=True)
    unit = np.vstack([shell, inner])
    out = []
    for k in range(steps):
        t = (k + 0.5) / steps
        semi = np.array([0.09 - 0.05 * t, 0.06, 0.025 + 0.01 * t])
        rot = rot_z(1.2 * t) @ rot_x(0.7 * t)
        centre = np.array([0.1 * t, 0.05, -0.02 * t])
        out.append((unit @ (rot * semi).T + centre, rot, semi))
    return out


def test_continuity_follows_the_body_axes_through_a_semi_axis_crossing() -> None:
    sequence = body_frame_sequence(60)
    previous = None
    label = None
    for pts, rot, semi in sequence:
        fit = mvee(pts, tol=1e-9, previous=previous)
        assert_valid_fit(fit, pts)
        # Which body axis each returned axis is: must never change along the motion.
        alignment = np.abs(rot.T @ fit.axes)
        assignment = tuple(int(i) for i in np.argmax(alignment, axis=0))
        assert np.all(alignment.max(axis=0) > 0.999)
        if label is None:
            label = assignment
        assert assignment == label
        np.testing.assert_allclose(fit.semi_axes, semi[list(label)], rtol=1e-5)
        if previous is not None:
            assert np.all(np.einsum("ij,ij->j", fit.axes, previous.axes) > 0.9)
        previous = fit
    # The crossing really happened: the axis that started longest ended shorter than another.
    first, last = sequence[0][2][list(label)], sequence[-1][2][list(label)]
    assert np.argmax(first) != np.argmax(last)


def test_without_previous_axes_are_sorted_and_would_swap() -> None:
    sequence = body_frame_sequence(20)
    labels = set()
    for pts, rot, _ in sequence:
        fit = mvee(pts)
        assert np.all(np.diff(fit.semi_axes) <= 0)
        labels.add(int(np.argmax(np.abs(rot.T @ fit.axes[:, 0]))))
    assert len(labels) == 2  # the largest axis switched body axes: why `previous` exists


def test_continuity_on_a_random_smooth_deformation() -> None:
    gen = rng(17)
    base = 0.05 * gen.normal(size=(5, 3))
    velocity = 0.02 * gen.normal(size=(5, 3))
    previous = None
    for k in range(100):
        t = k / 100
        pts = (base + velocity * math.sin(3 * t)) @ rot_z(0.8 * t).T
        fit = mvee(pts, previous=previous)
        assert_valid_fit(fit, pts)
        if previous is not None:
            assert np.all(np.einsum("ij,ij->j", fit.axes, previous.axes) > 0)
        previous = fit


def test_warm_start_gives_the_same_fit_in_fewer_iterations() -> None:
    gen = rng(18)
    base = 0.05 * gen.normal(size=(8, 3))
    drift = 0.001 * gen.normal(size=(8, 3))
    previous = mvee(base)
    warm_iterations = cold_iterations = 0
    for k in range(1, 20):
        pts = base + k * drift
        warm = mvee(pts, tol=1e-8, previous=previous)
        cold = mvee(pts, tol=1e-8)
        warm_iterations += warm.iterations
        cold_iterations += cold.iterations
        assert warm.volume == pytest.approx(cold.volume, rel=1e-7)
        np.testing.assert_allclose(warm.center, cold.center, atol=1e-7)
        np.testing.assert_allclose(np.sort(warm.semi_axes), np.sort(cold.semi_axes), rtol=1e-5)
        previous = warm
    assert warm_iterations < cold_iterations


def test_previous_with_other_rank_or_size_is_only_used_for_axes() -> None:
    flat = 0.05 * rng(19).normal(size=(5, 3))
    flat[:, 2] = 0.0
    prev = mvee(flat)
    solid = flat.copy()
    solid[0, 2] = 0.01
    fit = mvee(solid, previous=prev)
    assert_valid_fit(fit, solid)
    assert np.all(np.einsum("ij,ij->j", fit.axes, prev.axes) > 0)
    fewer = mvee(solid[:4], previous=prev)
    assert_valid_fit(fewer, solid[:4])


def test_left_handed_or_flipped_previous_still_gives_a_rotation() -> None:
    pts = 0.05 * rng(20).normal(size=(6, 3))
    base = mvee(pts)
    for flips in ([1, 1, -1], [-1, 1, 1], [-1, -1, -1]):
        weird = EllipsoidFit(
            base.center,
            base.semi_axes,
            base.axes * flips,
            base.rank,
            0,
            base.weights,
            0.0,
            True,
        )
        fit = mvee(pts, previous=weird)
        assert np.linalg.det(fit.axes) == pytest.approx(1.0)
        assert np.sum(np.einsum("ij,ij->j", fit.axes, weird.axes) > 0) >= 2


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------

BAD_POINTS = [
    np.zeros((0, 3)),
    np.zeros(3),
    np.zeros((4, 2)),
    np.zeros((2, 3, 1)),
    [[0.0, 0.0, math.nan]],
    [[0.0, math.inf, 0.0], [0.0, 0.0, 0.0]],
    [["a", "b", "c"]],
    [[0.0, 0.0], [0.0, 0.0, 0.0]],
]


@pytest.mark.parametrize("bad", BAD_POINTS)
@pytest.mark.parametrize(
    "func",
    [
        min_enclosing_sphere,
        mvee,
        affine_hull,
        lambda p: ellipsoid_contains(mvee(np.eye(3)), p),
    ],
)
def test_bad_points_raise_geometry_error(bad, func) -> None:
    with pytest.raises(GeometryError) as info:
        func(bad)
    message = str(info.value)
    assert "\n" not in message and ";" in message
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"tol": 0.0},
        {"tol": -1e-6},
        {"tol": math.nan},
        {"tol": "small"},
        {"thickness_fraction": 0.0},
        {"thickness_fraction": 1.5},
        {"previous": "fit"},
    ],
)
def test_bad_options_raise_geometry_error(kwargs) -> None:
    with pytest.raises(GeometryError):
        mvee(np.eye(3), **kwargs)
    with pytest.raises(GeometryError):
        affine_hull(np.eye(3), rank_tol=0.0)
