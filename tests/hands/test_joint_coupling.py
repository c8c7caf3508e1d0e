"""Mimic joints (synergy_kin.hands.coupling): a follower moves with its leader, and the coupled
hand's Jacobian column is the sum of the free hand's."""

from __future__ import annotations

import numpy as np

import synergy_kin as sk


def test_mimic_joint_follows_master(rng):
    coupled = sk.load_hand("dlr_hit2")
    free = sk.load_hand("dlr_hit2", mimic=False)
    assert coupled.nq == 15 and free.nq == 20
    assert "index_j4" in free.joint_names and "index_j4" not in coupled.joint_names
    q = rng.uniform(coupled.lower, coupled.upper)
    by_name = dict(zip(coupled.joint_names, q, strict=True))
    q_free = np.array(
        [by_name.get(n, by_name.get(n.replace("_j4", "_j3"))) for n in free.joint_names]
    )
    assert np.allclose(coupled.positions(q), free.positions(q_free), atol=1e-14)
    # the coupled hand's column for j3 is the sum of the free hand's j3 and j4 columns
    j_free = free.jacobian(q_free)
    k3, k4 = free.joint_names.index("middle_j3"), free.joint_names.index("middle_j4")
    c3 = coupled.joint_names.index("middle_j3")
    assert np.allclose(coupled.jacobian(q)[:, c3], j_free[:, k3] + j_free[:, k4], atol=1e-14)
