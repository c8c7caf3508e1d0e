"""One reading of a synergy argument: a basis, a pair (S, mean) or a matrix."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.errors import SynergyError
from synergy_kin.synergies.arrays import synergy_arrays


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


def test_a_basis_is_put_in_the_hand_s_joint_order_with_its_mean(hand):
    basis = sk.default_synergies()
    order = np.random.default_rng(0).permutation(hand.nq)
    names = tuple(basis.joint_names[i] for i in order)
    shuffled = sk.SynergyBasis(basis.S[order], mean=basis.mean[order], joint_names=names)
    S, mean = synergy_arrays(shuffled, hand)
    np.testing.assert_array_equal(S, basis.S)
    np.testing.assert_array_equal(mean, basis.mean)


def test_a_pair_a_matrix_and_a_vector(hand):
    S0 = np.arange(2.0 * hand.nq).reshape(hand.nq, 2)
    S, mean = synergy_arrays((S0, np.zeros(hand.nq)), hand)
    np.testing.assert_array_equal(S, S0)
    np.testing.assert_array_equal(mean, np.zeros(hand.nq))
    S, mean = synergy_arrays(S0, hand)
    assert mean is None and S.shape == (hand.nq, 2)
    S, mean = synergy_arrays(S0[:, 0], hand)  # one synergy
    assert S.shape == (hand.nq, 1) and mean is None
    S[0, 0] = -1.0  # a copy: the caller's array is not touched
    assert S0[0, 0] == 0.0


@pytest.mark.parametrize(
    ("synergies", "match"),
    [
        (np.zeros((19, 2)), r"shape \(19, 2\), expected \(20, nz\)"),
        (np.zeros((20, 0)), "shape"),
        (np.full((20, 2), np.inf), "NaN or inf"),
        ((np.zeros((20, 2)), np.zeros(19)), r"mean posture has shape \(19,\)"),
        ((np.zeros((20, 2)), np.full(20, np.nan)), "mean posture"),
        ("not numbers", "a matrix of numbers"),
        ((np.zeros((20, 2)), "zero"), "a matrix of numbers"),
    ],
)
def test_bad_synergies(hand, synergies, match):
    with pytest.raises(SynergyError, match=match) as exc:
        synergy_arrays(synergies, hand)
    assert "\n" not in str(exc.value)
