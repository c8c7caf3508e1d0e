"""The 21 hand landmarks (synergy_kin.human.landmarks): their frame and the mirror image of a
left hand."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import (
    BONES,
    LANDMARKS,
    N_LANDMARKS,
    PARADIGMATIC_FRAMES,
    TIPS,
    keypoint_frame,
    mirror_left,
)
from synergy_kin.human.synthetic import motion_angles


def _hand_in_frame(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """21 landmarks laid out in a known keypoint frame (rows F: its axes in world coordinates,
    origin o at the wrist): local coordinates -> world ``o + local @ F``."""
    local = rng.normal(scale=0.03, size=(N_LANDMARKS, 3))
    local[0] = 0.0  # the wrist at the origin
    local[9] = [0.0, 0.0, 0.09]  # the middle MCP on z
    # index and little MCPs differ along y (and z), not x: y is their difference off z
    local[5] = [0.01, 0.025, 0.085]
    local[17] = [0.01, -0.03, 0.07]
    F = Rotation.random(random_state=rng).as_matrix()
    o = rng.normal(scale=0.2, size=3)
    return local, F, o + local @ F


def test_landmark_tables_agree():
    assert len(LANDMARKS) == len(PARADIGMATIC_FRAMES) == N_LANDMARKS == 21
    assert [LANDMARKS[i] for i in TIPS] == [f"{f}_tip" for f in ("thumb", "index", "middle",
                                                                  "ring", "little")]  # fmt: skip
    # every landmark but the wrist ends exactly one bone of a finger chain
    ends = sorted(b for _, b in BONES[:20])
    assert ends == list(range(1, 21))


def test_keypoint_frame_of_points_in_a_known_frame_is_that_frame(rng):
    for _ in range(5):
        local, F, world = _hand_in_frame(rng)
        frame = keypoint_frame(world - world[0])
        assert np.allclose(frame, F, atol=1e-12)
        # the points in that frame are the local coordinates again
        assert np.allclose((world - world[0]) @ frame.T, local, atol=1e-12)


def test_keypoint_frame_is_a_rotation_with_y_toward_the_index(rng):
    _, _, world = _hand_in_frame(rng)
    frame = keypoint_frame(world)
    assert np.allclose(frame @ frame.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    local = (world - world[0]) @ frame.T
    assert local[5, 1] > local[17, 1]  # index side at +y
    assert local[9, 0] == pytest.approx(0.0, abs=1e-12)
    assert local[9, 1] == pytest.approx(0.0, abs=1e-12)
    assert local[9, 2] > 0.0


def test_keypoint_frame_does_not_depend_on_translation(rng):
    _, _, world = _hand_in_frame(rng)
    assert np.allclose(keypoint_frame(world), keypoint_frame(world + [1.0, -2.0, 0.5]))


def test_the_paradigmatic_hand_flexes_toward_plus_x():
    """A right hand in the keypoint frame: the fingertips of a fist lie at +x."""
    fit = HandFit()
    hand = fit.hand
    t = np.arange(40) / 20.0
    fist = motion_angles("power", t, hand.lower, hand.upper)[10]  # the first closing's peak
    kp = hand.positions(fist) @ fit.frame.T
    assert np.all(kp[list(TIPS), 0] > 0.01)


def test_mirror_left_twice_is_the_identity(rng):
    kp = rng.normal(scale=0.05, size=(7, N_LANDMARKS, 3))
    once = mirror_left(kp)
    assert not np.allclose(once, kp)
    assert np.array_equal(mirror_left(once), kp)
    assert np.array_equal(once[..., 1:], kp[..., 1:])
    assert np.array_equal(once[..., 0], -kp[..., 0])


def test_mirror_left_does_not_change_its_input(rng):
    kp = rng.normal(size=(N_LANDMARKS, 3))
    before = kp.copy()
    mirror_left(kp)
    assert np.array_equal(kp, before)


def test_mirror_left_flips_handedness():
    """The signed volume of wrist -> index MCP, little MCP, middle tip changes sign: a right
    hand becomes a left one (and a flexed right hand's tips go to -x)."""
    fit = HandFit()
    hand = fit.hand
    t = np.arange(40) / 20.0
    q = motion_angles("power", t, hand.lower, hand.upper)[10]
    right = hand.positions(q) @ fit.frame.T
    left = mirror_left(right)

    def chirality(kp):
        return np.linalg.det(np.stack([kp[5] - kp[0], kp[17] - kp[0], kp[12] - kp[0]]))

    assert chirality(right) != pytest.approx(0.0, abs=1e-9)
    assert np.sign(chirality(left)) == -np.sign(chirality(right))
    assert np.all(left[list(TIPS), 0] < -0.01)
    # the keypoint frame of the mirror image is still a rotation (a right-handed frame)
    assert np.linalg.det(keypoint_frame(left)) == pytest.approx(1.0)
