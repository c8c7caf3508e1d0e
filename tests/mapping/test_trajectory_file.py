"""trajectory.npz keeps everything a view or a plot of the run needs, ``meta`` included."""

from __future__ import annotations

import numpy as np

import synergy_kin as sk
from synergy_kin.mapping import FIELDS


def test_save_and_load_keep_arrays_names_and_meta(tmp_path):
    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("allegro_right")
    mapper = sk.Mapper(human, robot, "ellipsoid", "dls")
    zdot = np.zeros(mapper.nz)
    zdot[:2] = [1.0, 0.5]
    traj = mapper.run(zdot, duration=0.05, dt=0.01)
    assert traj.meta["hand_frame_r"] != np.eye(3).tolist()  # Allegro's frame is not identity
    traj.save_npz(tmp_path / "t.npz")
    back = sk.Trajectory.load_npz(tmp_path / "t.npz")
    assert set(back.arrays) == set(FIELDS)
    for key in FIELDS:
        np.testing.assert_array_equal(back.arrays[key], traj.arrays[key])
    assert back.meta == traj.meta
    assert (back.human_joints, back.robot_points) == (traj.human_joints, traj.robot_points)
