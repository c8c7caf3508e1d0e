"""Surface targets on a sphere and a box: their derivatives, normals and signed distances."""

from __future__ import annotations

import numpy as np
import pytest

from synergy_kin.errors import GeometryError
from synergy_kin.grasp import GraspObject
from synergy_kin.grasp.surface import (
    inward_normals,
    nearest_faces,
    signed_distance,
    surface_targets,
)


def _rotation(seed: int) -> np.ndarray:
    axes = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))[0]
    axes[:, 2] *= np.sign(np.linalg.det(axes))
    return axes


@pytest.mark.parametrize("size", [(0.05, 0.05, 0.05), (0.04, 0.06, 0.03)])
def test_target_derivatives_match_finite_differences(size):
    rng = np.random.default_rng(5)
    box = GraspObject("box", size, (_rotation(5), [0.01, -0.02, 0.03]))
    sphere = GraspObject("sphere", (0.03,), (np.eye(3), [0.01, -0.02, 0.03]))
    pts = box.center + 0.02 * rng.normal(size=(4, 3))
    faces = [0, 1, 2, 5]
    # a central difference of step h has error h^2 |f'''| / 6: targets are piecewise linear on a
    # box (exact away from the edges) and curve on the sphere's scale (r = 3 cm, contacts 1-4 cm
    # from the centre): (1e-6)^2 / (1e-2)^2 << 1e-6
    h, tol = 1e-6, 1e-6
    for obj, fc, margin in ((box, faces, 0.1), (sphere, None, 0.0)):
        tgt, d_pt, d_c, d_w = surface_targets(obj, pts, fc, margin)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            cases = (
                ((obj, pts + e), (obj, pts - e)),
                ((obj.displaced(e), pts), (obj.displaced(-e), pts)),
                ((obj.displaced(0 * e, e), pts), (obj.displaced(0 * e, -e), pts)),
            )
            for moved, derivative in zip(cases, (d_pt, d_c, d_w), strict=True):
                (o_plus, p_plus), (o_minus, p_minus) = moved
                got = (
                    surface_targets(o_plus, p_plus, fc, margin)[0]
                    - surface_targets(o_minus, p_minus, fc, margin)[0]
                ) / (2 * h)
                np.testing.assert_allclose(got, derivative[:, :, k], atol=tol)


def test_box_targets_lie_on_their_faces_inside_the_margin():
    size = (0.04, 0.06, 0.02)
    box = GraspObject("box", size, (_rotation(2), [0.0, 0.05, -0.02]))
    pts = box.center + 0.05 * np.random.default_rng(3).normal(size=(30, 3))
    faces = nearest_faces(box, pts)
    tgt = surface_targets(box, pts, faces, 0.2)[0]
    np.testing.assert_allclose(signed_distance(box, tgt), 0.0, atol=1e-15)
    loc = (tgt - box.center) @ box.rotation
    half = 0.5 * np.asarray(size)
    for i, f in enumerate(faces):
        a = f // 2
        assert loc[i, a] == pytest.approx(half[a] if f % 2 == 0 else -half[a], abs=1e-15)
        lateral = np.delete(np.abs(loc[i]) / half, a)
        assert np.all(lateral <= 0.8 + 1e-12)
    n = inward_normals(box, tgt, faces)
    # a point just inside along the normal is inside, one outside it is out
    assert np.all(signed_distance(box, tgt + 1e-4 * n) < 0)
    assert np.all(signed_distance(box, tgt - 1e-4 * n) > 0)


def test_sphere_targets_are_radial():
    sphere = GraspObject("sphere", (0.02,), (np.eye(3), [0.0, 0.05, -0.02]))
    pts = sphere.center + np.random.default_rng(4).normal(size=(10, 3))
    tgt = surface_targets(sphere, pts)[0]
    np.testing.assert_allclose(np.linalg.norm(tgt - sphere.center, axis=1), 0.02, rtol=1e-14)
    n = inward_normals(sphere, tgt)
    radial = (sphere.center - pts) / np.linalg.norm(sphere.center - pts, axis=1)[:, None]
    np.testing.assert_allclose(n, radial, atol=1e-14)
    assert nearest_faces(sphere, pts) == (-1,) * 10


def test_surface_needs_a_sphere_or_a_box():
    cylinder = GraspObject("cylinder", (0.01, 0.05))
    with pytest.raises(GeometryError, match="sphere or a box") as exc:
        surface_targets(cylinder, np.zeros((1, 3)))
    assert "\n" not in str(exc.value)
    box = GraspObject("box", (0.01, 0.01, 0.01))
    with pytest.raises(GeometryError, match="one box face"):
        surface_targets(box, np.ones((2, 3)), [0, 6])


def test_a_pose_from_xyz_rpy_turns_about_fixed_axes_roll_first():
    """URDF's rpy: roll about x, then pitch about the fixed y, then yaw about the fixed z."""
    from synergy_kin.grasp.objects import pose_from_xyz_rpy

    def turn(axis: int, angle: float) -> np.ndarray:
        c, s = np.cos(angle), np.sin(angle)
        i, j = (axis + 1) % 3, (axis + 2) % 3  # right-handed about ``axis``
        R = np.eye(3)
        R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
        return R

    roll, pitch, yaw = 0.3, -0.2, 0.9
    T = pose_from_xyz_rpy([0.01, 0.05, -0.04, roll, pitch, yaw])
    expected = turn(2, yaw) @ turn(1, pitch) @ turn(0, roll)
    # entries: sums of products of three sines and cosines, rounded in another order
    np.testing.assert_allclose(T[:3, :3], expected, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(T[:3, 3], [0.01, 0.05, -0.04])
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
