"""The affine hull of a point set (synergy_kin.objects.ellipsoid) and the compiled SVD behind it
(synergy_kin._kernels.linalg): rank, relative threshold, agreement with LAPACK."""

from __future__ import annotations

import numpy as np
import pytest
from objects_cases import random_rotation, rng

from synergy_kin.objects import RANK_TOL, affine_hull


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
