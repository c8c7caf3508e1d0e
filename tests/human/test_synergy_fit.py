"""Fitting the paradigmatic hand to keypoints within its first K synergies
(synergy_kin.human.synergy_fit): a posture of the synergies is recovered, every posture keeps the
joint limits, and the hand fitted is nearer the keypoints than the projection of the posture."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.synergy_fit import SynergyFit
from synergy_kin.synergies import default_synergies

K = 5
#: how far [rad] a fitted posture may be outside a limit: daqp's primal feasibility tolerance
#: (1e-6 by default), one step's worth (the next step starts from the posture itself)
TOL = 1e-6 + 1e-9


@pytest.fixture(scope="module")
def fit() -> SynergyFit:
    free = HandFit()
    basis = default_synergies().for_hand(free.hand)
    assert basis.mean is not None
    mean = np.clip(basis.mean, free.hand.lower, free.hand.upper)
    return SynergyFit(free, basis.S[:, :K], mean)


def _keypoints(fit: SynergyFit, q: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """The model's landmarks at ``q`` in the keypoint frame, ``scale`` times its size."""
    return scale * (fit.fit.hand.positions(q) @ fit.fit.frame.T)


def _inside(fit: SynergyFit, q: np.ndarray) -> bool:
    hand = fit.fit.hand
    return bool(np.all(q > hand.lower) and np.all(q < hand.upper))


def test_a_posture_of_the_synergies_is_recovered(fit, rng):
    done = 0
    while done < 4:
        z0 = rng.normal(scale=0.4, size=K)
        q0 = fit.mean + fit.S @ z0
        if not _inside(fit, q0):
            continue
        q, z = fit.fit_posture(_keypoints(fit, q0, scale=1.1))
        # damped Gauss-Newton on a zero residual: converged far below the damping's scale
        np.testing.assert_allclose(z, z0, atol=1e-6)
        np.testing.assert_allclose(q, q0, atol=1e-6)
        done += 1


def test_every_posture_keeps_the_joint_limits(fit):
    """A motion out to postures beyond the limits (hyperextended fingers): the fit's own
    posture ``mean + S z``, unclipped, stays inside them, and the limits do bind."""
    hand = fit.fit.hand
    names = list(hand.joint_names)
    fit.fit.reset()
    fit.reset()
    bound = 0
    for t in np.linspace(0.0, 1.0, 12):
        q = hand.start.copy()
        for finger in ("index", "middle", "ring", "little"):
            q[names.index(f"{finger}_j3")] = -0.8 * t  # the limit is 0
        fit.fit.fit(_keypoints(fit, q))  # the free fit first, as the retargeter does: the scale
        _, z = fit.fit_frame(_keypoints(fit, q))
        raw = fit.mean + fit.S @ z
        # daqp keeps its rows to its primal feasibility tolerance (1e-6 by default)
        assert np.all(raw >= hand.lower - TOL) and np.all(raw <= hand.upper + TOL)
        bound += int(np.any(np.isclose(raw, hand.lower, atol=TOL)
                            | np.isclose(raw, hand.upper, atol=TOL)))  # fmt: skip
    assert bound > 0


def test_the_fit_is_nearer_the_keypoints_than_the_projection(fit, rng):
    """Off the synergies' span, the landmarks of the fitted posture are nearer the hand's than
    those of the joint-space projection of its true posture (a posture the fit could take)."""
    hand = fit.fit.hand
    lo, hi = hand.lower, hand.upper
    pinv = np.linalg.pinv(fit.S)
    for _ in range(6):
        q0 = lo + (hi - lo) * rng.uniform(0.2, 0.8, size=lo.shape)
        truth = hand.positions(q0)
        q_fit, _ = fit.fit_posture(_keypoints(fit, q0))
        projected = np.clip(fit.mean + fit.S @ (pinv @ (q0 - fit.mean)), lo, hi)

        def rms(q, truth=truth):
            return float(np.sqrt(np.mean(np.sum((hand.positions(q) - truth) ** 2, axis=1))))

        assert rms(q_fit) < rms(projected)


def test_fit_posture_leaves_the_frame_by_frame_state(fit, rng):
    hand = fit.fit.hand
    fit.fit.reset()
    fit.reset()
    kp = _keypoints(fit, fit.mean + fit.S @ rng.normal(scale=0.1, size=K))
    fit.fit.fit(kp)
    fit.fit_frame(kp)
    before = fit.z.copy(), fit.fit.scale, fit.fit.q.copy()
    fit.fit_posture(_keypoints(fit, hand.start, scale=1.3))
    assert np.array_equal(fit.z, before[0])
    assert fit.fit.scale == before[1]
    assert np.array_equal(fit.fit.q, before[2])


def test_bad_synergies_are_named():
    free = HandFit()
    nq = free.hand.nq
    with pytest.raises(sk.MappingError, match=r"must be \(20, K\)"):
        SynergyFit(free, np.zeros((nq - 1, 2)), np.zeros(nq))
    with pytest.raises(sk.MappingError, match="outside the joint limits"):
        SynergyFit(free, np.zeros((nq, 2)), free.hand.upper + 1.0)
