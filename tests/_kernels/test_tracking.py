"""The compiled kernels of position-level object tracking (synergy_kin._kernels.tracking):
Kabsch's rotation, the shape matrix of an ellipsoid, the points an object's motion carries and
the tracking task. Expectations are derived from the formulas in the kernels' docstrings."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from synergy_kin._kernels import tracking as kernels
from synergy_kin.objects import fit_virtual_object


def _rotation(rng: np.random.Generator) -> np.ndarray:
    return Rotation.random(random_state=rng).as_matrix()


def _is_rotation(r: np.ndarray) -> bool:
    return bool(np.allclose(r @ r.T, np.eye(3), atol=1e-10) and np.isclose(np.linalg.det(r), 1.0))


def _cost(r: np.ndarray, p: np.ndarray, q: np.ndarray) -> float:
    pc, qc = p - p.mean(axis=0), q - q.mean(axis=0)
    return float(np.sum((pc @ r.T - qc) ** 2))


# ------------------------------------------------------------------------------------ kabsch


@pytest.mark.parametrize("n", [3, 5, 12])
def test_kabsch_recovers_a_rotation_of_translated_points(rng, n):
    for _ in range(5):
        R = _rotation(rng)
        p = rng.normal(scale=0.05, size=(n, 3))
        q = p @ R.T + rng.normal(size=3)
        r = kernels.kabsch(p, q)
        assert np.allclose(r, R, atol=1e-10)
        assert _is_rotation(r)


def test_kabsch_of_noisy_points_is_the_optimal_rotation(rng):
    """Against scipy's own Kabsch (align_vectors: the proper rotation of least squares)."""
    for _ in range(5):
        p = rng.normal(size=(8, 3))
        q = p @ _rotation(rng).T + rng.normal(scale=0.2, size=(8, 3)) + 3.0
        r = kernels.kabsch(p, q)
        ref, _ = Rotation.align_vectors(q - q.mean(axis=0), p - p.mean(axis=0))
        assert np.allclose(r, ref.as_matrix(), atol=1e-8)


def test_kabsch_of_a_mirror_image_is_a_proper_rotation(rng):
    """A reflected set: never a reflection, and the best rotation there is (scipy's)."""
    for _ in range(5):
        p = rng.normal(size=(7, 3)) * [3.0, 2.0, 1.0]
        q = p @ np.diag([-1.0, 1.0, 1.0]) @ _rotation(rng).T
        r = kernels.kabsch(p, q)
        assert _is_rotation(r)
        ref, _ = Rotation.align_vectors(q - q.mean(axis=0), p - p.mean(axis=0))
        assert _cost(r, p, q) == pytest.approx(_cost(ref.as_matrix(), p, q), rel=1e-9, abs=1e-12)
        # and no better than the reflection itself, which fits exactly
        assert _cost(r, p, q) > 1e-3


def test_kabsch_of_a_flat_set_is_the_rotation(rng):
    for _ in range(5):
        R = _rotation(rng)
        p = rng.normal(size=(6, 3))
        p[:, 2] = 0.0  # coplanar: the third singular value is zero
        r = kernels.kabsch(p, p @ R.T - 1.0)
        assert np.allclose(r, R, atol=1e-10)
        assert _is_rotation(r)


def test_kabsch_of_a_mirrored_flat_set_is_the_identity():
    """Mirroring a planar set through its plane changes nothing: the identity fits exactly."""
    p = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 1.0, 0.0]])
    r = kernels.kabsch(p, p @ np.diag([1.0, 1.0, -1.0]))
    assert np.allclose(r, np.eye(3), atol=1e-12)


@pytest.mark.parametrize("direction", [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 2.0, 3.0]])
def test_kabsch_of_a_collinear_set_turns_the_line_and_is_a_rotation(rng, direction):
    d = np.asarray(direction) / np.linalg.norm(direction)
    R = _rotation(rng)
    p = np.outer(rng.normal(size=5), d)
    r = kernels.kabsch(p, p @ R.T + 0.5)
    assert _is_rotation(r)
    assert np.allclose(r @ d, R @ d, atol=1e-10)  # the line's turn is determined, the rest free


def test_kabsch_of_two_points_is_a_rotation(rng):
    R = _rotation(rng)
    p = rng.normal(size=(2, 3))
    r = kernels.kabsch(p, p @ R.T)
    assert _is_rotation(r)
    d = p[1] - p[0]
    assert np.allclose(r @ d, R @ d, atol=1e-10)


# ------------------------------------------------------------------------------ shape matrix


def test_shape_matrix_is_u_diag_u_transpose_and_its_inverse(rng):
    U = _rotation(rng)
    s = np.array([0.05, 0.03, 0.01])
    pad = 0.004
    M = kernels.shape_matrix(U, s, pad, False)
    assert np.allclose(M, U @ np.diag(s + pad) @ U.T, atol=1e-15)
    assert np.allclose(M, M.T, atol=1e-15)
    Minv = kernels.shape_matrix(U, s, pad, True)
    assert np.allclose(Minv @ M, np.eye(3), atol=1e-12)
    # it maps each axis to itself, stretched by its padded semi-axis
    for j in range(3):
        assert np.allclose(M @ U[:, j], (s[j] + pad) * U[:, j], atol=1e-15)


@pytest.mark.parametrize("inverse", [False, True])
def test_shape_matrix_does_not_depend_on_the_order_or_signs_of_the_axes(rng, inverse):
    U = _rotation(rng)
    s = np.array([0.07, 0.04, 0.02])
    ref = kernels.shape_matrix(U, s, 0.01, inverse)
    for order in ([1, 0, 2], [2, 1, 0], [1, 2, 0]):
        for signs in ([1.0, 1.0, 1.0], [-1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, -1.0, -1.0]):
            U2 = np.ascontiguousarray(U[:, order] * signs)
            M = kernels.shape_matrix(U2, np.ascontiguousarray(s[order]), 0.01, inverse)
            assert np.allclose(M, ref, atol=1e-14)


def test_shape_matrix_turns_with_its_axes(rng):
    U, R = _rotation(rng), _rotation(rng)
    s = np.array([0.06, 0.05, 0.01])
    M = kernels.shape_matrix(U, s, 0.0, False)
    assert np.allclose(kernels.shape_matrix(R @ U, s, 0.0, False), R @ M @ R.T, atol=1e-14)


def test_shape_matrix_of_equal_semi_axes_is_isotropic_whatever_the_axes(rng):
    s = np.full(3, 0.03)
    M = kernels.shape_matrix(_rotation(rng), s, 0.01, False)
    assert np.allclose(M, 0.04 * np.eye(3), atol=1e-15)


# ---------------------------------------------------------------------------- carried points


class _Scene:
    """A calibration: human points and object, the robot's points and object, a robot frame."""

    def __init__(self, rng: np.random.Generator, pad_ratio: float = 0.3) -> None:
        self.pad_ratio = pad_ratio
        self.P0 = rng.normal(scale=[0.05, 0.04, 0.02], size=(5, 3)) + [0.01, 0.08, 0.03]
        self.human0 = fit_virtual_object("ellipsoid", self.P0)
        self.inverse0 = kernels.shape_matrix(
            np.ascontiguousarray(self.human0.axes),
            self.human0.semi_axes,
            pad_ratio * float(self.human0.semi_axes.max()),
            True,
        )
        self.Q0 = rng.normal(scale=[0.06, 0.03, 0.04], size=(4, 3)) + [0.0, 0.1, 0.05]
        self.C0 = self.Q0.mean(axis=0) + [0.002, -0.001, 0.003]
        self.frame = _rotation(rng)  # rows: the common axes in the robot's base coordinates

    def carry(
        self,
        points: np.ndarray,
        scale: float,
        pad: float | None = None,
        pairs: np.ndarray | None = None,
        tip_weight: float = 0.0,
    ) -> np.ndarray:
        obj = fit_virtual_object("ellipsoid", points)
        if pad is None:
            pad = self.pad_ratio * float(obj.semi_axes.max())
        if pairs is None:
            pairs = np.full(len(self.Q0), -1, dtype=np.int64)
        return kernels.carried_points(
            np.ascontiguousarray(points), obj.center, np.ascontiguousarray(obj.axes),
            obj.semi_axes, pad, self.P0, self.human0.center, self.inverse0, self.Q0, self.C0,
            scale, self.frame, pairs, tip_weight,
        )  # fmt: skip

    def to_base(self, common: np.ndarray) -> np.ndarray:
        """Points (n, 3) of the common frame in the robot's base frame (``frame^T x``)."""
        return common @ self.frame


def test_carried_points_without_motion_are_the_robot_points(rng):
    scene = _Scene(rng)
    for k in (1.0, 0.7, 2.5):
        out = scene.carry(scene.P0.copy(), k)
        assert np.allclose(out, scene.to_base(scene.Q0), atol=1e-9)


def test_carried_points_follow_a_rigid_motion(rng):
    """Human points moved by (R, t): the object turns by R (about the robot's centre C0) and
    moves by k t: ``C0 + k (c - c0) + R (Q0 - C0)``, with ``c - c0 = R c0 + t - c0``."""
    scene = _Scene(rng)
    c0 = scene.human0.center
    for k in (1.0, 1.6):
        R, t = _rotation(rng), rng.normal(scale=0.05, size=3)
        out = scene.carry(scene.P0 @ R.T + t, k)
        expected = scene.C0 + k * (R @ c0 + t - c0) + (scene.Q0 - scene.C0) @ R.T
        assert np.allclose(out, scene.to_base(expected), atol=1e-7)


def test_carried_points_of_coinciding_objects_move_rigidly_with_the_human_points(rng):
    """Robot points = human points, k = 1: the targets are the human points moved."""
    scene = _Scene(rng)
    scene.Q0, scene.C0 = scene.P0.copy(), scene.human0.center.copy()
    R, t = _rotation(rng), np.array([0.03, -0.02, 0.01])
    moved = scene.P0 @ R.T + t
    assert np.allclose(scene.carry(moved, 1.0), scene.to_base(moved), atol=1e-7)


def test_carried_points_scale_with_a_uniform_scale_about_the_centre(rng):
    """Human points scaled by s about the object's centre, pad proportional to the object (as
    the tracker gives it): ``M M0^-1 = s I``, so the targets are ``C0 + s (Q0 - C0)``."""
    scene = _Scene(rng)
    c0 = scene.human0.center
    for s in (0.6, 1.3):
        out = scene.carry(c0 + s * (scene.P0 - c0), 1.0)
        assert np.allclose(out, scene.to_base(scene.C0 + s * (scene.Q0 - scene.C0)), atol=1e-7)


def test_carried_points_with_a_fixed_pad_scale_each_axis_by_its_padded_ratio(rng):
    """The same scaling with the pad kept at its calibration value p0: the strain along axis j
    is ``(s a_j + p0) / (a_j + p0)``: a thin axis (a_j small against p0) hardly strains."""
    scene = _Scene(rng)
    c0, a, U = scene.human0.center, scene.human0.semi_axes, scene.human0.axes
    p0 = scene.pad_ratio * float(a.max())
    s = 1.4
    out = scene.carry(c0 + s * (scene.P0 - c0), 1.0, pad=p0)
    F = U @ np.diag((s * a + p0) / (a + p0)) @ U.T
    expected = scene.C0 + (scene.Q0 - scene.C0) @ F.T
    assert np.allclose(out, scene.to_base(expected), atol=1e-7)
    assert not np.allclose(out, scene.to_base(scene.C0 + s * (scene.Q0 - scene.C0)), atol=1e-4)


def test_carried_points_translate_by_k_times_the_human_centre(rng):
    scene = _Scene(rng)
    t = np.array([0.01, 0.02, -0.03])
    k = 0.8
    out = scene.carry(scene.P0 + t, k)
    assert np.allclose(out, scene.to_base(scene.Q0 + k * t), atol=1e-8)


# ----------------------------------------------------------------------------- tracking task


def _explicit_task(targets, points, J, w):
    """The weighted least squares of the docstring, built directly: rows of the shape error
    (each point about the mean) and the mean's error times w."""
    n, nq = points.shape[0], J.shape[1]
    e = (targets - points).reshape(n, 3)
    Ji = J.reshape(n, 3, nq)
    e_mean, J_mean = e.mean(axis=0), Ji.mean(axis=0)
    A = np.vstack([(Ji - J_mean).reshape(3 * n, nq), w * J_mean])
    b = np.concatenate([(e - e_mean).reshape(-1), w * e_mean])
    return A, b


@pytest.mark.parametrize(("n", "nq", "w"), [(4, 16, 0.3), (3, 9, 1.0), (5, 6, 2.0)])
def test_tracking_task_is_the_weighted_least_squares(rng, n, nq, w):
    targets = rng.normal(scale=0.05, size=(n, 3))
    points = rng.normal(scale=0.05, size=(n, 3))
    J = rng.normal(scale=0.1, size=(3 * n, nq))
    task, err = kernels.tracking_task(targets, points, J, w, 1.0)
    assert task.shape == (3 * n, nq) and err.shape == (3 * n,)
    A, b = _explicit_task(targets, points, J, w)
    # the same cost for every joint velocity, up to the factor n / w^2
    for _ in range(5):
        x = rng.normal(size=nq)
        cost = np.sum((A @ x - b) ** 2)
        assert np.sum((task @ x - err) ** 2) == pytest.approx(n / w**2 * cost, rel=1e-10)
    # so the same normal equations, and the same (minimum-norm) least-squares solution
    assert np.allclose(task.T @ task, n / w**2 * (A.T @ A), atol=1e-12)
    assert np.allclose(task.T @ err, n / w**2 * (A.T @ b), atol=1e-12)
    x_task = np.linalg.lstsq(task, err, rcond=None)[0]
    x_ref = np.linalg.lstsq(A, b, rcond=None)[0]
    assert np.allclose(x_task, x_ref, atol=1e-8)


def test_tracking_task_rows_are_mean_plus_a_times_the_deviation(rng):
    n, nq, w, gain = 4, 7, 0.3, 0.6
    targets = rng.normal(size=(n, 3))
    points = rng.normal(size=(n, 3))
    J = rng.normal(size=(3 * n, nq))
    task, err = kernels.tracking_task(targets, points, J, w, gain)
    a = np.sqrt(n) / w
    Ji, e = J.reshape(n, 3, nq), targets - points
    Jm, em = Ji.mean(axis=0), e.mean(axis=0)
    assert np.allclose(task, (Jm + a * (Ji - Jm)).reshape(3 * n, nq), atol=1e-12)
    assert np.allclose(err, gain * (em + a * (e - em)).reshape(-1), atol=1e-12)


def test_tracking_task_error_scales_with_the_gain_and_vanishes_on_target(rng):
    n, nq = 3, 5
    targets = rng.normal(size=(n, 3))
    J = rng.normal(size=(3 * n, nq))
    points = rng.normal(size=(n, 3))
    t1, e1 = kernels.tracking_task(targets, points, J, 0.5, 1.0)
    t2, e2 = kernels.tracking_task(targets, points, J, 0.5, 0.25)
    assert np.array_equal(t1, t2)
    assert np.allclose(e2, 0.25 * e1, atol=1e-15)
    _, e0 = kernels.tracking_task(targets, targets.copy(), J, 0.5, 1.0)
    assert np.allclose(e0, 0.0, atol=1e-15)


def test_tracking_task_with_weight_sqrt_n_is_the_plain_point_task(rng):
    """w = sqrt(n): a = 1, the rows are J and the error the targets' (no reweighting)."""
    n, nq = 4, 8
    targets, points = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    J = rng.normal(size=(3 * n, nq))
    task, err = kernels.tracking_task(targets, points, J, np.sqrt(n), 1.0)
    assert np.allclose(task, J, atol=1e-12)
    assert np.allclose(err, (targets - points).reshape(-1), atol=1e-12)


def test_a_tip_s_own_motion_is_added_at_the_robot_s_scale(rng):
    """tip_weight w adds ``w k (P_j - c - F (P0_j - c0))`` to robot point i (j = pairs[i]): with
    robot points that are the human's at scale k about the centres (Q0_i = C0 + k (P0_j - c0)),
    w = 1 gives the human points at scale k, ``C0 + k (P_j - c0)``, whatever the motion; w = 0
    the object's carrying alone; and a point paired with nothing is carried alone."""
    scene = _Scene(rng)
    k = 1.6
    pairs = np.array([0, 2, 3, 4], dtype=np.int64)
    scene.Q0 = scene.C0 + k * (scene.P0[pairs] - scene.human0.center)
    moved = scene.P0 + rng.normal(scale=0.01, size=scene.P0.shape)  # a motion no object holds
    full = scene.carry(moved, k, pairs=pairs, tip_weight=1.0)
    expected = scene.to_base(scene.C0 + k * (moved[pairs] - scene.human0.center))
    np.testing.assert_allclose(full, expected, rtol=0, atol=1e-12)
    alone = scene.carry(moved, k, pairs=pairs, tip_weight=0.0)
    assert np.abs(alone - expected).max() > 1e-3  # the object alone does not hold it
    half = scene.carry(moved, k, pairs=pairs, tip_weight=0.5)
    np.testing.assert_allclose(half, 0.5 * (alone + full), rtol=0, atol=1e-12)
    unpaired = scene.carry(moved, k, pairs=np.array([0, -1, 3, 4], dtype=np.int64), tip_weight=1.0)
    np.testing.assert_allclose(unpaired[1], alone[1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(unpaired[[0, 2, 3]], full[[0, 2, 3]], rtol=0, atol=1e-12)
