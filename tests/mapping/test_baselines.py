"""The baseline mappings (synergy_kin.mapping.joint_to_joint, fingertip)."""

from __future__ import annotations

import numpy as np
import pytest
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


def test_fingertip_pairs_points_by_finger_whatever_their_order(human):
    """Allegro's tips listed index, middle, ring, thumb: each follows the human tip of its own
    finger (by position the robot's index would follow the human thumb)."""
    order = ["link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip"]
    robot = sk.load_hand("allegro_right", reference_points=order)
    mapper = Mapper(human, robot, "fingertip", "pinv", random_synergies(human.nq, 3))
    choices = mapper.method.choices()
    assert choices["point_pairs"] == {
        "link_3.0_tip": "index_tip", "link_7.0_tip": "middle_tip",
        "link_11.0_tip": "ring_tip", "link_15.0_tip": "thumb_tip",
    }  # fmt: skip
    assert choices["point_pairs_from"]["link_15.0_tip"] == "same finger: thumb"
    assert list(mapper.method.point_pairs) == [1, 2, 3, 0]
    (note,) = mapper.method.notes()
    assert "link_3.0_tip <- index_tip (same finger: index)" in note


def test_fingertip_pairs_from_the_config_name_and_position(human, tmp_path):
    modular = sk.load_hand("modular")  # its config's [point_pairs]: f2 plays the thumb
    method = Mapper(human, modular, "fingertip", "pinv", random_synergies(human.nq, 2)).method
    assert method.choices()["point_pairs"] == {
        "f1_tip": "index_tip", "f2_tip": "thumb_tip", "f3_tip": "middle_tip"
    }
    assert set(method.choices()["point_pairs_from"].values()) == {"[point_pairs]"}
    # points on the palm: no finger; the same name, else the same position
    palm = sk.load_hand("dlr_hit2", reference_points=[("palm", (0.01, 0, 0)), "index_tip"])
    pads = sk.load_hand("paradigmatic", reference_points=[("palm", (0, 0, 0)), "thumb_tip"])
    method = Mapper(pads, palm, "fingertip", "pinv", random_synergies(pads.nq, 2)).method
    # the human has no point on an index finger: its point 1 (the thumb's) by position
    assert method.choices()["point_pairs_from"] == {"palm": "by name", "index_tip": "by position"}
    assert method.choices()["point_pairs"] == {"palm": "palm", "index_tip": "thumb_tip"}
    cfg = tmp_path / "hand.toml"
    cfg.write_text('urdf = "project:modular.urdf"\n[point_pairs]\nf1_tip = "nose_tip"\n')
    with pytest.raises(sk.MappingError, match="nose_tip.*not a reference point"):
        Mapper(human, sk.load_hand(cfg), "fingertip", "pinv", random_synergies(human.nq, 2))
