"""The task interface: what a task asks of one step of a solve.

A task has one method, :meth:`Task.objective`: from the hand's state and the step ``dt`` it gives
a least-squares :class:`~synergy_kin.solvers.problem.Objective` ``weight |J q̇ - e|²`` (or None
when it asks nothing this step). A task may hold its target (set between steps, as pink's
``FrameTask.set_target``); it keeps nothing of a step.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from synergy_kin.hands.points import PointSet
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Objective

__all__ = ["Task", "point_kinematics"]


class Task(ABC):
    """A least-squares term of each step's solve, from the hand's state."""

    #: Whether the hand's state must keep its collision placements up to date for this task.
    needs_collisions: ClassVar[bool] = False

    @abstractmethod
    def objective(self, state: HandState, dt: float) -> Objective | None:
        """The task's objective for the step ``dt`` [s] from ``state`` (q̇ [rad/s] in the hand's
        joint order), or None when it asks nothing this step."""


def point_kinematics(state: HandState, points: PointSet | None) -> tuple[np.ndarray, np.ndarray]:
    """Positions (n, 3) [m] and Jacobian (3n, nq) of ``points`` at ``state`` (None: the state's
    own points, computed by its update)."""
    if points is None or points is state.point_set:
        return state.points, state.jacobian
    return state.point_kinematics(points)
