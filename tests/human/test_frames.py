"""One tracked frame (synergy_kin.human.frames): its fields and the per-frame keypoint checks,
the same rules as a recording's."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human.frames import (
    HAND_SIZE_RANGE,
    Frame,
    check_frame,
    hand_size,
    keypoint_frames,
)
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.recording import HAND_SIZE_RANGE as RECORDING_RANGE
from synergy_kin.human.recording import check_keypoints


@pytest.fixture(scope="module")
def hand() -> np.ndarray:
    """The paradigmatic hand's 21 landmarks at its start, in the keypoint frame [m]."""
    fit = HandFit()
    return fit.hand.positions(fit.hand.start) @ fit.frame.T


def _one_line(match: str, fn, *args) -> str:
    with pytest.raises(sk.ConfigurationError, match=match) as info:
        fn(*args)
    assert "\n" not in str(info.value)
    return str(info.value)


def test_a_lost_frame_is_nan_and_not_detected():
    f = Frame.lost(0.5, index=3)
    assert not f.detected and f.handedness == "" and f.score == 0.0 and f.index == 3
    assert np.isnan(f.keypoints).all() and f.keypoints.shape == (21, 3)
    assert np.isnan(f.image_landmarks).all() and f.image_landmarks.shape == (21, 2)
    assert np.isnan(f.wrist_rotation).all()


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"keypoints": np.zeros((20, 3))}, "keypoints have shape"),
        ({"image_landmarks": np.zeros((21, 3))}, "image landmarks have shape"),
        ({"wrist_rotation": np.zeros(3)}, "wrist rotation"),
        ({"handedness": "Right"}, "handedness"),
        ({"t": float("nan")}, "time"),
    ],
)
def test_a_malformed_frame_is_one_line(kwargs, match):
    args = {"t": 0.0, **kwargs}
    _one_line(match, lambda: Frame(**args))


def test_one_frame_is_checked_like_a_recording(hand):
    assert check_frame(hand).shape == (21, 3)
    assert check_frame(hand.reshape(63)).shape == (21, 3)
    assert np.isnan(check_frame(np.full((21, 3), np.nan))).all()  # a lost hand passes
    # millimetres: the same message for one frame and for a recording (one definition)
    one = _one_line("millimetres", check_frame, hand * 1000.0)
    rec = _one_line("millimetres", check_keypoints, (hand * 1000.0)[None])
    assert one == rec
    _one_line("other units", check_frame, hand / 100.0)
    bad = hand.copy()
    bad[4] = np.nan
    _one_line("1 of 21 landmarks is NaN", check_frame, bad)
    bad[4] = np.inf
    _one_line("inf", check_frame, bad)
    _one_line("2 frames", check_frame, np.stack([hand, hand]))
    _one_line("shape", check_frame, np.zeros((21, 2)))
    assert HAND_SIZE_RANGE is RECORDING_RANGE


def test_hand_size_is_the_wrist_to_middle_mcp_distance(hand, rng):
    assert hand_size(hand) == pytest.approx(np.linalg.norm(hand[9] - hand[0]))
    frames = hand[None] + rng.normal(scale=0.01, size=(5, 21, 3))
    sizes = hand_size(frames)
    assert sizes.shape == (5,)
    np.testing.assert_allclose(sizes, np.linalg.norm(frames[:, 9] - frames[:, 0], axis=1))
    assert keypoint_frames(frames.reshape(5, 63)).shape == (5, 21, 3)
