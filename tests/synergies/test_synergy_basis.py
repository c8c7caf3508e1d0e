"""SynergyBasis: its checks, selections (subset, first, posture) and fitting to a hand."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.errors import SynergyError
from synergy_kin.synergies import SynergyBasis


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


def sample_basis(rng, hand, names=True) -> SynergyBasis:
    q = hand.lower + (hand.upper - hand.lower) * rng.uniform(0.2, 0.8, size=(30, hand.nq))
    basis = SynergyBasis.from_postures(q, hand.joint_names, 4)
    return basis if names else SynergyBasis(basis.S, basis.mean)


def test_a_nonzero_extra_row_is_not_a_wrist(rng, hand):
    basis = sample_basis(rng, hand, names=False)
    extra = SynergyBasis(np.vstack([np.ones((1, basis.nz)), basis.S]))
    with pytest.raises(SynergyError, match="21 rows but hand paradigmatic has 20 joints"):
        extra.for_hand(hand)
    with pytest.raises(SynergyError, match="transposed"):
        SynergyBasis(basis.S.T).for_hand(hand)


def test_for_hand_reorders_named_rows(rng, hand):
    basis = sample_basis(rng, hand)
    perm = rng.permutation(hand.nq)
    shuffled = SynergyBasis(
        basis.S[perm], basis.mean[perm], tuple(np.array(hand.joint_names)[perm])
    )
    fitted = shuffled.for_hand(hand)
    np.testing.assert_array_equal(fitted.S, basis.S)
    np.testing.assert_array_equal(fitted.mean, basis.mean)
    names = list(hand.joint_names)
    names[3] = "thumb_wrist"
    renamed = SynergyBasis(basis.S, basis.mean, tuple(names))
    with pytest.raises(SynergyError, match="lacks hand joints thumb_j4") as exc:
        renamed.for_hand(hand)
    assert "thumb_wrist" in str(exc.value) and "\n" not in str(exc.value)
    with pytest.raises(SynergyError, match="rows"):
        SynergyBasis(basis.S[:5]).for_hand("paradigmatic")


def test_subset_and_first(rng, hand):
    basis = sample_basis(rng, hand)
    sub = basis.subset([2, 0])
    np.testing.assert_array_equal(sub.S, basis.S[:, [2, 0]])
    np.testing.assert_array_equal(sub.explained_variance, basis.explained_variance[[2, 0]])
    assert sub.mean is basis.mean or np.array_equal(sub.mean, basis.mean)
    first = basis.first(2)
    assert first.nz == 2 and first.nq == hand.nq
    np.testing.assert_array_equal(
        first.explained_variance_ratio, basis.explained_variance_ratio[:2]
    )
    q = first.posture([0.1, -0.2])
    np.testing.assert_allclose(q, basis.mean + basis.S[:, :2] @ [0.1, -0.2])
    for bad, match in (([4], "out of range"), ([0, 0], "repeat"), ([], "no synergies")):
        with pytest.raises(SynergyError, match=match):
            basis.subset(bad)
    for k in (0, 5, 1.5):
        with pytest.raises(SynergyError, match="first"):
            basis.first(k)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: SynergyBasis(np.array([[1.0, np.nan], [0.0, 1.0]])), "NaN or inf"),
        (lambda: SynergyBasis(np.zeros((2, 2, 2))), "2-D"),
        (lambda: SynergyBasis(np.array([[1.0, 0.0], [0.0, 0.0]])), "all zeros"),
        (lambda: SynergyBasis(np.eye(3), mean=[0.0, 1.0]), r"mean posture .* shape \(2,\)"),
        (lambda: SynergyBasis(np.eye(2), joint_names=("a", "a")), "duplicate"),
        (lambda: SynergyBasis(np.eye(2), joint_names=("a",)), "names 1 joint but"),
    ],
)
def test_bad_bases(make, match):
    with pytest.raises(SynergyError, match=match) as exc:
        make()
    assert "\n" not in str(exc.value)
