"""The joint-to-joint baseline: ``q̇_r = C q̇_h`` with a joint correspondence C.

The correspondence is a table ``{robot_joint: human_joint}`` or ``{robot_joint: [human_joint,
gain]}`` (the ``[joint_to_joint]`` table of a hand config, ``Hand.joint_to_joint``); unmatched
robot joints stay still.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.mapping.method import MappingMethod, register_method

if TYPE_CHECKING:
    from synergy_kin.hands import Hand
    from synergy_kin.mapping.state import MappingState

__all__ = ["JointToJoint", "joint_to_joint_matrix"]


def joint_to_joint_matrix(human: Hand, robot: Hand, table: Mapping[str, Any]) -> np.ndarray:
    """The joint-to-joint matrix C (robot nq x human nq) from ``{robot_joint: human_joint}``.

    A value may be a human joint name (gain 1) or a ``[name, gain]`` pair.
    """
    C = np.zeros((robot.nq, human.nq))
    for r_name, spec in table.items():
        h_name, gain = (spec, 1.0) if isinstance(spec, str) else (spec[0], float(spec[1]))
        if r_name not in robot.joint_names:
            raise MappingError(
                f"joint_to_joint names robot joint {r_name!r}, which "
                f"{robot.name} lacks; use one of {', '.join(robot.joint_names[:6])}, ..."
            )
        if h_name not in human.joint_names:
            raise MappingError(
                f"joint_to_joint names human joint {h_name!r}, which "
                f"{human.name} lacks; use one of {', '.join(human.joint_names[:6])}, ..."
            )
        C[robot.joint_names.index(r_name), human.joint_names.index(h_name)] = gain
    return C


@register_method
class JointToJoint(MappingMethod):
    """Each robot joint moves as its corresponding human joint (times a gain).

    Parameters
    ----------
    joint_to_joint
        ``{robot_joint: human_joint or [human_joint, gain]}``; default: the robot config's
        ``[joint_to_joint]`` table.
    """

    name = "joint_to_joint"
    target = "joints"
    min_points = 0
    options = ("joint_to_joint",)

    def __init__(
        self,
        human: Hand,
        robot: Hand,
        rotation: np.ndarray,
        joint_to_joint: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(human, robot, rotation)
        table = joint_to_joint if joint_to_joint is not None else robot.joint_to_joint
        if not table:
            raise MappingError(
                f"no joint correspondence for {robot.name}; give "
                "joint_to_joint={robot_joint: human_joint} or a [joint_to_joint] config table"
            )
        self.C = joint_to_joint_matrix(human, robot, table)

    def velocity_map(self, state: MappingState) -> np.ndarray:
        return self.C

    def robot_target(self, state: MappingState, qdot_h: np.ndarray) -> np.ndarray:
        return self.C @ qdot_h
