"""The figure of a closed grasp: its object outlines lie on the objects, its stick figure reaches
the hand's reference points."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.grasp.objects import GraspObject, pose_from_xyz_rpy
from synergy_kin.outputs.grasp_plot import object_outline, stick_figure

POSE = pose_from_xyz_rpy([0.01, 0.05, -0.04, 0.3, -0.2, 0.9])


def _local(points: np.ndarray) -> np.ndarray:
    """Points [m, hand base frame] in the object's frame."""
    return (points - POSE[:3, 3]) @ POSE[:3, :3]


def test_a_sphere_outline_lies_on_the_sphere():
    lines, hull = object_outline(GraspObject("sphere", (0.02,), POSE))
    assert hull.shape == (0, 3) and len(lines) >= 6
    np.testing.assert_allclose(np.linalg.norm(_local(np.vstack(lines)), axis=1), 0.02)


def test_a_box_outline_is_its_twelve_edges():
    size = np.array([0.02, 0.04, 0.06])
    lines, _ = object_outline(GraspObject("box", tuple(size), POSE))
    assert len(lines) == 12
    local = np.abs(_local(np.vstack(lines)))
    # every end point is a corner, and every edge runs along one axis
    np.testing.assert_allclose(local, np.broadcast_to(size / 2, local.shape), atol=1e-12)
    for line in lines:
        step = _local(line[1:]) - _local(line[:1])
        assert np.count_nonzero(np.abs(step) > 1e-12) == 1


def test_a_cylinder_outline_lies_on_its_side_and_rims():
    lines, _ = object_outline(GraspObject("cylinder", (0.015, 0.06), POSE))
    local = _local(np.vstack(lines))
    np.testing.assert_allclose(np.hypot(local[:, 0], local[:, 1]), 0.015)
    assert np.all(np.abs(local[:, 2]) <= 0.03 + 1e-12)


def test_a_mesh_is_drawn_by_its_hull_vertices(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    path = tmp_path / "box.stl"
    trimesh.creation.box((0.02, 0.04, 0.06)).export(path)
    lines, hull = object_outline(GraspObject("mesh", (), POSE, str(path)))
    assert lines == [] and hull.shape == (8, 3)
    np.testing.assert_allclose(np.abs(_local(hull)), np.tile([0.01, 0.02, 0.03], (8, 1)))


def test_the_stick_figure_reaches_the_reference_points():
    hand = sk.load_hand("paradigmatic")
    q = 0.5 * (hand.lower + hand.upper)
    ends = np.vstack([s[1] for s in stick_figure(hand, q)])
    for p in hand.positions(q):
        assert np.min(np.linalg.norm(ends - p, axis=1)) < 1e-12
