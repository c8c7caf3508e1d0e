"""The preallocated arrays of a mapping run, filled one sample at a time."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from synergy_kin.mapping.state import MappingState
from synergy_kin.mapping.trajectory import FIELDS, Trajectory, field_shape

if TYPE_CHECKING:
    from synergy_kin.mapping.mapper import Mapper

__all__ = ["Recorder"]


class Recorder:
    """Records ``n`` samples of ``mapper``'s run (:data:`synergy_kin.mapping.trajectory.FIELDS`)."""

    def __init__(self, mapper: Mapper, n: int) -> None:
        h, r = mapper.human, mapper.robot
        sizes = {
            "T": n, "nz": mapper.nz, "nq_h": h.nq, "nq_r": r.nq,
            "n_h": h.n_points, "n_r": r.n_points,
        }  # fmt: skip
        self.arrays = {key: np.zeros(field_shape(key, sizes)) for key in FIELDS}
        self.mapper = mapper

    def add(self, k: int, st: MappingState, zdot: np.ndarray, qdot_r: np.ndarray) -> None:
        """Sample ``k``: the mapper's time and z, the state, the rates applied from it on."""
        a, m = self.arrays, self.mapper
        a["t"][k], a["z"][k], a["zdot"][k] = m.time, m.z, zdot
        a["q_h"][k], a["q_r"][k], a["qdot_r"][k] = st.q_h, st.q_r, qdot_r
        a["p_h"][k], a["p_r"][k] = st.p_h, st.p_r
        for side, obj in (("h", st.object_h), ("r", st.object_r)):
            a[f"center_{side}"][k] = obj.center
            a[f"semi_axes_{side}"][k] = obj.semi_axes
            a[f"axes_{side}"][k] = obj.axes
            a[f"radius_{side}"][k] = obj.radius
        a["k_sc"][k] = st.k_sc

    def trajectory(self) -> Trajectory:
        """The recorded run, with the names and the metadata of the mapping."""
        m = self.mapper
        return Trajectory(
            self.arrays,
            human_joints=m.human.joint_names,
            robot_joints=m.robot.joint_names,
            human_points=m.human.point_names,
            robot_points=m.robot.point_names,
            meta={
                "method": m.method.name,
                "solver": m.solver.name,
                "human": m.human.name,
                "robot": m.robot.name,
                # rotations base -> common hand frame that the mapping used (identity without
                # frame alignment), so that views compare the two hands' motions
                "hand_frame_h": (m.human.hand_frame if m.align_frames else np.eye(3)).tolist(),
                "hand_frame_r": (m.robot.hand_frame if m.align_frames else np.eye(3)).tolist(),
            },
        )
