"""Fitting the paradigmatic hand to 21 keypoints (synergy_kin.human.hand_fit): the person's
scale, the posture, the warm start across frames, the joint limits."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.synthetic import synthetic_recording


@pytest.fixture(scope="module")
def fit() -> HandFit:
    return HandFit()


def _keypoints(fit: HandFit, q: np.ndarray, scale: float) -> np.ndarray:
    """The model's landmarks at ``q`` in the keypoint frame, ``scale`` times its size."""
    return scale * (fit.hand.positions(q) @ fit.frame.T)


def _posture(fit: HandFit, rng: np.random.Generator) -> np.ndarray:
    """A random posture well inside the limits."""
    lo, hi = fit.hand.lower, fit.hand.upper
    return lo + (hi - lo) * rng.uniform(0.25, 0.75, size=lo.shape)


def test_the_model_frame_is_a_rotation(fit):
    assert np.allclose(fit.frame @ fit.frame.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(fit.frame) == pytest.approx(1.0)


def test_to_model_undoes_the_keypoint_frame_and_the_scale(fit, rng):
    fit.reset()
    q = _posture(fit, rng)
    kp = _keypoints(fit, q, 1.13)
    assert np.allclose(fit.to_model(kp), fit.hand.positions(q), atol=1e-12)
    assert fit.scale == pytest.approx(1.13, rel=1e-12)
    # the scale is fixed by the first frame: a second, larger hand is not rescaled
    assert np.allclose(fit.to_model(2.0 * kp), 2.0 * fit.hand.positions(q), atol=1e-12)
    fit.reset()
    assert fit.scale is None


@pytest.mark.parametrize("scale", [0.85, 1.0, 1.2])
def test_fit_recovers_a_known_posture_and_scale(fit, rng, scale):
    """Repeated, a frame is fitted exactly (warm start: each call continues from the last)."""
    fit.reset()
    q = _posture(fit, rng)
    kp = _keypoints(fit, q, scale)
    for _ in range(10):
        q_fit, rms = fit.fit(kp)
    assert fit.scale == pytest.approx(scale, rel=1e-12)
    assert np.allclose(q_fit, q, atol=1e-3)
    assert rms < 1e-5
    assert np.all(q_fit >= fit.hand.lower) and np.all(q_fit <= fit.hand.upper)


def test_a_palm_unlike_the_model_s_does_not_move_the_fingers(fit, rng):
    """A person whose finger roots sit elsewhere on the palm (on the shared video MediaPipe's
    thumb CMC lies 28 mm from the model's) with the same finger postures: each finger is fitted
    from the model's own root, so the posture is recovered exactly."""
    fit.reset()
    q = _posture(fit, rng)
    model = fit.hand.positions(q)
    for root in (1, 5, 13, 17):  # each finger's landmarks: root .. root + 3
        model[root : root + 4] += rng.uniform(-0.02, 0.02, size=3)  # the whole finger moves
    kp = model @ fit.frame.T
    fit.scale = 1.0  # the moved roots change the bone lengths the scale is taken from
    for _ in range(10):
        q_fit, rms = fit.fit(kp)
    assert np.allclose(q_fit, q, atol=1e-3)
    assert rms < 1e-5


def test_fit_reports_the_distance_left(rng):
    """Two steps from the open hand to a far posture leave a distance; it falls call by call."""
    fit = HandFit(cold_iterations=2)
    kp = _keypoints(fit, _posture(fit, rng), 1.0)
    rms = [fit.fit(kp)[1] for _ in range(4)]
    assert rms[0] > 1e-4
    assert rms[-1] < rms[0] / 10
    # the RMS is that of the last linear step: close to the true distance once near
    true = np.sqrt(np.mean(np.sum((fit.hand.positions(fit.q) - fit.to_model(kp)) ** 2, axis=1)))
    assert true == pytest.approx(rms[-1], rel=0.5, abs=1e-6)


def test_fit_stays_inside_the_joint_limits(fit):
    """Keypoints of a posture outside the limits (hyperextended fingers) give a posture inside."""
    fit.reset()
    q = fit.hand.start.copy()
    names = list(fit.hand.joint_names)
    for finger in ("index", "middle", "ring"):
        q[names.index(f"{finger}_j3")] = -0.6  # the limit is 0
    kp = _keypoints(fit, q, 1.0)
    for _ in range(6):
        q_fit, rms = fit.fit(kp)
        assert np.all(q_fit >= fit.hand.lower - 1e-12)
        assert np.all(q_fit <= fit.hand.upper + 1e-12)
    assert rms > 1e-3  # the posture cannot be reached


def test_warm_start_follows_a_motion(fit):
    """Frame after frame the fit follows a synthetic motion within a few hundredths of a radian
    after the first frames; fitting every frame from the open hand with as few steps does not,
    with many steps (the first frame's) it does."""
    kp, angles = synthetic_recording("synergies", seconds=2.0, fps=30, noise=0.0, dropped=0.0,
                                     scale=1.07)  # fmt: skip
    fit.reset()
    warm = np.array([fit.fit(frame)[0] for frame in kp.frames])
    assert fit.scale == pytest.approx(1.07, rel=1e-9)
    warm_error = np.abs(warm - angles.frames).max(axis=1)
    assert warm_error[5:].max() < 0.05
    short, converged = HandFit(cold_iterations=fit.iterations), HandFit()
    cold, first = [], []
    for frame in kp.frames[5:]:
        short.reset()
        converged.reset()
        cold.append(short.fit(frame)[0])
        first.append(converged.fit(frame)[0])
    cold_error = np.abs(np.array(cold) - angles.frames[5:]).max(axis=1)
    assert cold_error.mean() > 5 * warm_error[5:].mean()
    assert np.abs(np.array(first) - angles.frames[5:]).max() < 1e-6


def test_reset_forgets_the_warm_start(fit, rng):
    fit.reset()
    kp = _keypoints(fit, _posture(fit, rng), 1.0)
    first = fit.fit(kp)[0]
    fit.fit(kp)
    fit.reset()
    assert np.array_equal(fit.fit(kp)[0], first)


def test_a_frame_without_bone_lengths(fit):
    fit.reset()
    with pytest.raises(sk.ConfigurationError, match="no bone lengths"):
        fit.to_model(np.zeros((21, 3)))
    assert fit.scale is None
