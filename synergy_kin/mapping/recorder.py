"""The preallocated arrays of a mapping run, filled one sample at a time."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from synergy_kin.mapping.state import MappingState
from synergy_kin.mapping.trajectory import FIELDS, Trajectory, field_shape

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["Recorder"]


class Recorder:
    """Records ``n`` samples of a mapping run of ``nz`` synergies from ``human`` to ``robot``
    (:data:`synergy_kin.mapping.trajectory.FIELDS`), by ``method`` and ``solver`` (names), the
    hands' frames aligned or not (``align_frames``)."""

    def __init__(
        self,
        human: Hand,
        robot: Hand,
        nz: int,
        n: int,
        *,
        method: str,
        solver: str,
        align_frames: bool,
    ) -> None:
        h, r = human, robot
        sizes = {
            "T": n, "nz": nz, "nq_h": h.nq, "nq_r": r.nq,
            "n_h": h.n_points, "n_r": r.n_points,
        }  # fmt: skip
        self.arrays = {key: np.zeros(field_shape(key, sizes)) for key in FIELDS}
        self.human, self.robot = human, robot
        self.method, self.solver, self.align_frames = method, solver, align_frames

    def add(
        self,
        k: int,
        t: float,
        z: np.ndarray,
        st: MappingState,
        zdot: np.ndarray,
        qdot_r: np.ndarray,
    ) -> None:
        """Sample ``k``: the mapper's time ``t`` [s] and ``z``, the state, the rates applied
        from it on."""
        a = self.arrays
        a["t"][k], a["z"][k], a["zdot"][k] = t, z, zdot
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
        human, robot, align = self.human, self.robot, self.align_frames
        return Trajectory(
            self.arrays,
            human_joints=human.joint_names,
            robot_joints=robot.joint_names,
            human_points=human.point_names,
            robot_points=robot.point_names,
            meta={
                "method": self.method,
                "solver": self.solver,
                "human": human.name,
                "robot": robot.name,
                # rotations base -> common hand frame that the mapping used (identity without
                # frame alignment), so that views compare the two hands' motions
                "hand_frame_h": (human.hand_frame if align else np.eye(3)).tolist(),
                "hand_frame_r": (robot.hand_frame if align else np.eye(3)).tolist(),
            },
        )
