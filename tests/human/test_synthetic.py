"""Synthetic human motion (synergy_kin.human.synthetic): keypoints and joint angles of the
paradigmatic hand moving, with noise and dropped frames."""

from __future__ import annotations

import numpy as np
import pytest

from synergy_kin.human import MOTIONS, keypoint_frame, synthetic_recording
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.synthetic import motion_angles


@pytest.fixture(scope="module")
def fit() -> HandFit:
    return HandFit()


@pytest.mark.parametrize("motion", MOTIONS)
def test_every_motion_is_finite_and_inside_the_limits(fit, motion):
    kp, angles = synthetic_recording(motion, seconds=1.0, fps=30.0, noise=0.0, dropped=0.0)
    assert kp.kind == "keypoints" and angles.kind == "angles"
    assert kp.frames.shape == (30, 21, 3) and angles.frames.shape == (30, 20)
    assert np.isfinite(kp.frames).all() and np.isfinite(angles.frames).all()
    assert np.array_equal(kp.t, np.arange(30) / 30.0) and np.array_equal(kp.t, angles.t)
    hand = fit.hand
    assert np.all(angles.frames >= hand.lower) and np.all(angles.frames <= hand.upper)
    # it moves
    assert np.ptp(angles.frames, axis=0).max() > 0.5
    # the keypoints are the angles' landmarks in the keypoint frame, at the person's size (1.05)
    for i in (0, 13, 29):
        expected = 1.05 * (hand.positions(angles.frames[i]) @ fit.frame.T)
        assert np.allclose(kp.frames[i], expected, atol=1e-12)


def test_the_keypoints_are_in_the_keypoint_frame(fit):
    kp, _ = synthetic_recording("power", seconds=1.0, fps=20.0, noise=0.0, dropped=0.0)
    for frame in kp.frames:
        assert np.allclose(frame[0], 0.0, atol=1e-12)  # the wrist at the origin
        assert np.allclose(keypoint_frame(frame), np.eye(3), atol=1e-9)


def test_the_scale_is_the_hand_size(fit):
    kp1, _ = synthetic_recording("pinch", seconds=0.5, noise=0.0, dropped=0.0, scale=1.0)
    kp2, _ = synthetic_recording("pinch", seconds=0.5, noise=0.0, dropped=0.0, scale=0.8)
    assert np.allclose(kp2.frames, 0.8 * kp1.frames, atol=1e-15)


def test_noise_has_the_standard_deviation_asked(fit):
    clean, _ = synthetic_recording("fingers", seconds=2.0, noise=0.0, dropped=0.0)
    noisy, _ = synthetic_recording("fingers", seconds=2.0, noise=0.003, dropped=0.0, seed=4)
    residual = noisy.frames - clean.frames
    assert np.std(residual) == pytest.approx(0.003, rel=0.05)
    assert abs(np.mean(residual)) < 3e-4


def test_dropped_frames_are_nan_in_both_recordings_but_never_the_first():
    kp, angles = synthetic_recording("pinch", seconds=10.0, fps=30.0, dropped=0.2, seed=3)
    lost = np.isnan(kp.frames).any(axis=(1, 2))
    # a dropped frame is NaN entirely, in the keypoints and the angles alike
    assert np.array_equal(lost, np.isnan(kp.frames).all(axis=(1, 2)))
    assert np.array_equal(lost, np.isnan(angles.frames).all(axis=1))
    assert np.array_equal(lost, np.isnan(angles.frames).any(axis=1))
    assert not lost[0]
    assert 0.12 < lost.mean() < 0.28  # 300 frames, 20 % lost


def test_a_short_recording_with_drops_loses_at_least_one_frame():
    """The README's 2-s pinch at 2 % (1.2 frames expected) had none with seed 0."""
    for seed in range(5):
        kp, angles = synthetic_recording("pinch", seconds=2.0, seed=seed)
        lost = np.isnan(kp.frames).all(axis=(1, 2))
        assert lost.sum() >= 1 and not lost[0]
        assert np.array_equal(lost, np.isnan(angles.frames).all(axis=1))
    kp, _ = synthetic_recording("pinch", seconds=2.0, dropped=0.0)
    assert np.isfinite(kp.frames).all()


def test_recordings_that_lost_frames_at_random_are_unchanged():
    """The benchmark's 4-s recordings (seeds 3-6) lost frames by chance; the at-least-one rule
    adds none to them: the same frames as the Bernoulli draw alone."""
    for seed in (3, 4, 5, 6):
        kp, _ = synthetic_recording("synergies", seconds=4.0, seed=seed)
        rng = np.random.default_rng(seed)
        rng.normal(size=kp.frames.shape)
        expected = rng.random(len(kp)) < 0.02
        expected[0] = False
        assert expected.any()
        assert np.array_equal(np.isnan(kp.frames).all(axis=(1, 2)), expected)


def test_no_drops_no_nan_and_the_seed_repeats():
    a, _ = synthetic_recording("synergies", seconds=1.0, dropped=0.0, seed=7)
    b, _ = synthetic_recording("synergies", seconds=1.0, dropped=0.0, seed=7)
    c, _ = synthetic_recording("synergies", seconds=1.0, dropped=0.0, seed=8)
    assert np.isfinite(a.frames).all()
    assert np.array_equal(a.frames, b.frames)
    assert not np.allclose(a.frames, c.frames)


def test_an_unknown_motion(fit):
    with pytest.raises(ValueError, match="unknown motion 'wave'"):
        motion_angles("wave", np.arange(5) / 5.0, fit.hand.lower, fit.hand.upper)
