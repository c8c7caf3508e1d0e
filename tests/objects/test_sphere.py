"""Minimum enclosing sphere (synergy_kin.objects.sphere, compiled in synergy_kin._kernels.sphere):
known answers, brute force, optimality, warm starts.

Reference answers come from independent code written here (brute force over supports, a numerical
minimax) or from closed forms.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from objects_cases import (
    BAD_POINTS,
    HYPOTHESIS,
    point_sets,
    random_rotation,
    rng,
    rot_x,
    rot_z,
)
from scipy.optimize import minimize

from synergy_kin._kernels import sphere as sphere_kernel
from synergy_kin.errors import GeometryError
from synergy_kin.objects import min_enclosing_sphere, min_enclosing_sphere_warm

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


# --------------------------------------------------------------------------------------------
# Minimum enclosing sphere: warm start along a motion
# --------------------------------------------------------------------------------------------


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
