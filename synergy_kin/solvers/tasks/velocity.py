"""A velocity task: the points moved at a given velocity (a mapping's target)."""

from __future__ import annotations

import numpy as np

from synergy_kin.hands.points import PointSet
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Objective
from synergy_kin.solvers.tasks.task import Task, point_kinematics

__all__ = ["VelocityTask"]


class VelocityTask(Task):
    """``|J q̇ - ṗ*|²``: the points at the velocity ``ṗ*`` (3n,) [m/s] (:meth:`set_target`).

    Parameters
    ----------
    points
        The points (default: the state's own).
    """

    def __init__(self, points: PointSet | None = None) -> None:
        self.points = points
        self.target: np.ndarray | None = None

    def set_target(self, velocity: np.ndarray) -> None:
        """The points' velocity (3n,) [m/s] from now on."""
        self.target = velocity

    def objective(self, state: HandState, dt: float) -> Objective | None:
        if self.target is None:
            return None
        J = state.jacobian if self.points is None else point_kinematics(state, self.points)[1]
        return Objective(J, self.target)
