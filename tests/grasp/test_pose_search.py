"""The object-pose search: never worse than the default pose, its best grasp is what closing
there gives, the same search each run, bad counts refused."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.errors import ConfigurationError
from synergy_kin.grasp.closing import close_hand
from synergy_kin.grasp.epsilon import ferrari_canny
from synergy_kin.grasp.object_pose import default_object_pose
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.pose_search import search_object_pose
from synergy_kin.grasp.remapped import RemappedSynergies
from synergy_kin.synergies import default_synergies

SPHERE = GraspObject("sphere", (0.03,))


@pytest.fixture(scope="module")
def modular():
    human, hand = sk.load_hand("paradigmatic"), sk.load_hand("modular")
    mapper = sk.Mapper(human, hand, "ellipsoid", "pinv", default_synergies(), synergy_indices=[0])
    return hand, mapper


def _rank(closure, eps):
    return (eps, int(np.sum(closure.touched)), closure.contacts.n)


def _eps(closure):
    c = closure.contacts
    if not c.n:
        return 0.0
    return ferrari_canny(c.points, c.normals, closure.object.center, mu=0.5,
                         length=closure.object.radius).epsilon  # fmt: skip


def test_one_pose_is_the_default_pose(modular):
    hand, mapper = modular
    S = mapper.synergy_matrix()
    found = search_object_pose(hand, SPHERE, S, 1.0, n=1)
    obj, _ = default_object_pose(hand, SPHERE, S, 1.0)
    np.testing.assert_array_equal(found.object.center, obj.center)
    np.testing.assert_array_equal(found.closure.q, close_hand(hand, obj, S, 1.0).q)
    assert found.tried == 1 and found.epsilon == found.default_epsilon


@pytest.mark.parametrize("remapped", [False, True])
def test_the_best_pose_is_no_worse_than_the_default_and_closes_as_found(modular, remapped):
    hand, mapper = modular
    S = mapper.synergy_matrix()
    along = RemappedSynergies(mapper) if remapped else S
    found = search_object_pose(hand, SPHERE, along, 1.0, n=12)
    end = along.q_h.copy() if remapped else None  # where the search left the field
    obj, _ = default_object_pose(hand, SPHERE, S, 1.0)
    default = close_hand(hand, obj, along, 1.0)
    assert _rank(found.closure, found.epsilon) >= _rank(default, _eps(default))
    assert found.default_epsilon == pytest.approx(_eps(default), abs=1e-12)
    # the closure it returns is the one closing at its pose gives, and its epsilon that one's
    again = close_hand(hand, found.object, along, 1.0)
    if remapped:  # the field was left at the end of the closure returned
        np.testing.assert_array_equal(along.q_h, end)
    np.testing.assert_array_equal(again.q, found.closure.q)
    assert found.epsilon == pytest.approx(_eps(again), abs=1e-12)
    assert 1 <= found.tried <= 12


def test_the_same_seed_gives_the_same_search(modular):
    hand, mapper = modular
    S = mapper.synergy_matrix()
    a = search_object_pose(hand, SPHERE, S, 1.0, n=6, seed=3)
    b = search_object_pose(hand, SPHERE, S, 1.0, n=6, seed=3)
    np.testing.assert_array_equal(a.object.center, b.object.center)
    np.testing.assert_array_equal(a.closure.q, b.closure.q)


@pytest.mark.parametrize("n", [0, -2, 1.5])
def test_a_bad_count_is_refused(modular, n):
    hand, mapper = modular
    with pytest.raises(ConfigurationError, match="n >= 1"):
        search_object_pose(hand, SPHERE, mapper.synergy_matrix(), 1.0, n=n)
