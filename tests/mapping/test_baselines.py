"""The baseline mappings (synergy_kin.mapping.joint_to_joint, fingertip)."""

from __future__ import annotations

import numpy as np
from mapping_cases import random_synergies

import synergy_kin as sk
from synergy_kin.mapping import Mapper

# the `human` fixture (mapping_cases.py)
pytest_plugins = ["mapping_cases"]


def test_joint_to_joint_moves_only_matched_joints(human):
    robot = sk.load_hand("modular")
    corr = {"f1_j1": "index_j2", "f2_j2": ["thumb_j3", -0.5]}
    S = random_synergies(human.nq, 3)
    mapper = Mapper(human, robot, "joint_to_joint", "dls", S, joint_to_joint=corr)
    Sr = mapper.synergy_matrix()
    assert np.allclose(Sr[robot.joint_names.index("f1_j1")], S[human.joint_names.index("index_j2")])
    assert np.allclose(
        Sr[robot.joint_names.index("f2_j2")], -0.5 * S[human.joint_names.index("thumb_j3")]
    )
    moved = {"f1_j1", "f2_j2"}
    for name, row in zip(robot.joint_names, Sr, strict=True):
        if name not in moved:
            assert not row.any()


def test_fingertip_robot_points_follow_scaled_human_points(human):
    robot = sk.load_hand("allegro_right")
    S = random_synergies(human.nq, 3)
    mapper = Mapper(human, robot, "fingertip", "pinv", S)
    st = mapper.state()
    zdot = np.array([0.2, -0.1, 0.3])
    pdot_h = (st.J_h @ S @ zdot).reshape(-1, 3)
    pdot_r = (st.J_r @ mapper.robot_velocity(zdot, 0.01)).reshape(-1, 3)
    # allegro's points are listed thumb, index, middle, ring: the first four human points; their
    # velocities are turned from the human's base frame into the robot's
    R = robot.hand_frame.T @ human.hand_frame
    assert np.allclose(pdot_r, st.k_sc * pdot_h[:4] @ R.T, atol=1e-10)
