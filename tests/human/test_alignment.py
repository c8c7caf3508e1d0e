"""Landmarks to the wrist's keypoint frame (synergy_kin.human.alignment): the frame recovered
under any rotation and offset, a left hand mirrored, a degenerate palm lost (not NaN), the side
of a hand from its thumb."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from synergy_kin.human.alignment import (
    SIDE_MARGIN,
    align,
    hand_side,
    palm_rotation,
    thumb_side,
    to_wrist_frame,
)
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import keypoint_frame, mirror_left


@pytest.fixture(scope="module")
def local() -> np.ndarray:
    """A right hand in its keypoint frame: the paradigmatic hand, half closed [m]."""
    fit = HandFit()
    q = fit.hand.start + 0.5 * (fit.hand.upper - fit.hand.start)
    pts = fit.hand.positions(q)
    R = keypoint_frame(pts)
    return (pts - pts[0]) @ R.T


def test_the_keypoint_frame_is_recovered_under_any_pose(local, rng):
    for _ in range(20):
        F = Rotation.random(random_state=rng).as_matrix()
        o = rng.normal(scale=0.3, size=3)
        world = o + local @ F  # rows of F: the keypoint axes in world coordinates
        keypoints, R = align(world)
        np.testing.assert_allclose(keypoints, local, atol=1e-12)
        np.testing.assert_allclose(R, F, atol=1e-12)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        assert keypoints[9, 2] > 0 and abs(keypoints[9, :2]).max() < 1e-12  # z to the middle MCP
        assert keypoints[5, 1] > keypoints[17, 1] and abs(keypoints[5, 0] - keypoints[17, 0]) < 0.02


def test_a_left_hand_is_mirrored_into_the_right_one(local, rng):
    F = Rotation.random(random_state=rng).as_matrix()
    left_world = mirror_left(local) @ F  # a left hand: the mirror image of the right one
    np.testing.assert_allclose(to_wrist_frame(left_world, left=True), local, atol=1e-12)
    # without the mirroring, it is the mirror image (x -> -x)
    np.testing.assert_allclose(to_wrist_frame(left_world), mirror_left(local), atol=1e-12)


def _palm(points) -> np.ndarray:
    pts = np.zeros((21, 3))
    pts[[0, 5, 9, 17]] = points
    return pts


@pytest.mark.parametrize(
    "palm",
    [
        [[0, 0, 0], [0, 0, 0.12], [0, 0, 0.09], [0, 0, 0.06]],  # collinear: all on z
        [[0, 0, 0]] * 4,  # one point
        [[0, 0, 0], [0.001, 0.005, 0.11], [0, 0, 0.09], [0, 0, 0.06]],  # MCP row 6 deg off z
        [[0, 0, 0], [0, 0.001, 0.09], [0, 0, 0.09], [0, -0.001, 0.09]],  # MCP row 2 mm long
        [[0, 0, 0], [0, 0.02, 0.08], [np.nan, 0, 0.09], [0, -0.02, 0.07]],  # a NaN
    ],
)
def test_a_degenerate_palm_is_a_lost_frame_not_a_nan_rotation(palm):
    pts = _palm(np.array(palm, dtype=float))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division by zero on the way
        assert palm_rotation(pts) is None
        assert align(pts) is None and to_wrist_frame(pts) is None


def test_a_palm_just_inside_the_limit_gives_a_rotation():
    # the MCP row at 15 degrees to the wrist-middle line (sine 0.26 > 0.2)
    a = np.radians(15)
    pts = _palm([[0, 0, 0], [0, 0.04 * np.sin(a), 0.07 + 0.04 * np.cos(a)], [0, 0, 0.09],
                 [0, 0, 0.07]])  # fmt: skip
    R = palm_rotation(pts)
    assert R is not None and np.isfinite(R).all()


def test_the_side_of_a_hand_from_its_thumb(local, rng):
    assert thumb_side(local) > SIDE_MARGIN
    assert hand_side(local) == "right"
    assert hand_side(mirror_left(local)) == "left"
    # a recording: the side of two thirds of the deciding frames, NaN frames skipped
    frames = np.stack([local] * 6 + [mirror_left(local)] * 2 + [np.full((21, 3), np.nan)])
    assert hand_side(frames) == "right"
    assert hand_side(np.stack([local] * 3 + [mirror_left(local)] * 3)) == ""
    flat = local.copy()
    flat[:, 0] = 0.0  # every point in the palm plane: nothing decides
    assert hand_side(flat) == ""
    # invariant under the hand's pose: the side is read in its own keypoint frame
    F = Rotation.random(random_state=rng).as_matrix()
    assert hand_side(to_wrist_frame(rng.normal(size=3) + local @ F)) == "right"


def test_the_synthetic_recordings_are_right_hands_and_their_mirrors_left():
    from synergy_kin.human.synthetic import MOTIONS, synthetic_recording

    for motion in MOTIONS:
        frames = synthetic_recording(motion, seconds=3.0)[0].frames
        assert hand_side(frames) == "right", motion
        assert hand_side(mirror_left(frames)) == "left", motion
