"""A person's postures fitted to keypoint recordings, for learning their own synergies."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from synergy_kin.errors import ConfigurationError
from synergy_kin.human import postures_from_keypoints, synthetic_recording
from synergy_kin.human.landmarks import mirror_left


@pytest.fixture(scope="module")
def motion():
    # the paradigmatic hand's own motion along three default synergies, noiseless, with losses
    return synthetic_recording("synergies", seconds=4.0, noise=0.0, dropped=0.05, seed=2)


def test_the_fit_recovers_the_motion_and_its_subspace(motion):
    keypoints, angles = motion
    fitted = postures_from_keypoints([keypoints])
    tracked = np.isfinite(keypoints.frames).all(axis=(1, 2))
    assert fitted.postures.shape == (tracked.sum(), 20)
    assert fitted.frames_lost == (~tracked).sum() >= 1
    # the model's own keypoints: the fit leaves what its damped steps (5e-3 m) do not close
    assert fitted.residual.max() < 1e-4
    true = angles.frames[tracked]
    # the subspace of the motion (three synergies): principal angles well under a degree
    top = [np.linalg.svd(x - x.mean(axis=0), full_matrices=False)[2][:3].T
           for x in (true, fitted.postures)]  # fmt: skip
    assert np.degrees(scipy.linalg.subspace_angles(*top)).max() < 0.5
    np.testing.assert_allclose(fitted.postures.mean(axis=0), true.mean(axis=0), atol=0.02)


def test_a_left_hand_mirrored_gives_the_right_hands_postures(motion):
    keypoints, _ = motion
    right = postures_from_keypoints([keypoints])
    left = postures_from_keypoints([mirror_left(keypoints.frames)], left=True)
    np.testing.assert_array_equal(left.postures, right.postures)


def test_each_recording_is_fitted_from_its_own_scale(motion):
    keypoints, _ = motion
    one = postures_from_keypoints([keypoints])
    # the same hand 20 % larger: the same postures (the fit's scale is each recording's own)
    both = postures_from_keypoints([keypoints, 1.2 * keypoints.frames])
    n = len(one.postures)
    np.testing.assert_allclose(both.postures[n:], one.postures, atol=1e-9)
    np.testing.assert_allclose(both.residual[n:], 1.2 * one.residual, rtol=1e-6, atol=1e-12)


def test_no_tracked_frame_and_angles_are_refused(motion):
    keypoints, angles = motion
    with pytest.raises(ConfigurationError, match="no hand tracked"):
        postures_from_keypoints([np.full((5, 21, 3), np.nan)])
    partly = keypoints.frames[:5].copy()
    partly[:, 8] = np.nan  # the index tip lost in every frame
    with pytest.raises(ConfigurationError, match="no frame"):
        postures_from_keypoints([partly])
    with pytest.raises(ConfigurationError, match="joint angles"):
        postures_from_keypoints([angles])
