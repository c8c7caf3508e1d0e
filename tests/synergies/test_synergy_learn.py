"""Learning a basis from postures: posture files and learn_synergies."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.errors import SynergyWarning
from synergy_kin.synergies import SynergyBasis, learn_synergies, read_postures


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


def test_read_postures(tmp_path, hand, rng):
    q = rng.uniform(0, 1, size=(5, 3))
    np.savetxt(tmp_path / "p.csv", q, delimiter=",", header="a,b,c", comments="# postures\n")
    back, names = read_postures(tmp_path / "p.csv")
    np.testing.assert_allclose(back, q, rtol=1e-15)
    assert names == ("a", "b", "c")
    np.save(tmp_path / "p.npy", q)
    back, names = read_postures(tmp_path / "p.npy")
    assert names is None and np.array_equal(back, q)


def test_learn_synergies_matches_names_and_warns_outside_limits(tmp_path, hand, rng):
    q = hand.lower + (hand.upper - hand.lower) * rng.uniform(0.1, 0.9, size=(25, hand.nq))
    perm = rng.permutation(hand.nq)
    header = ",".join(np.array(hand.joint_names)[perm])
    np.savetxt(tmp_path / "p.csv", q[:, perm], delimiter=",", header=header, comments="")
    learnt = learn_synergies(tmp_path / "p.csv", hand, 3)
    direct = SynergyBasis.from_postures(q, hand.joint_names, 3)
    np.testing.assert_allclose(learnt.S, direct.S, atol=1e-10)
    np.testing.assert_allclose(learnt.mean, direct.mean, atol=1e-12)
    assert learnt.source == "PCA of p.csv"
    with pytest.warns(SynergyWarning, match="outside the joint limits"):
        learn_synergies(np.degrees(q), hand)
