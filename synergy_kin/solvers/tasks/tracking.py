"""Tracking: the points pulled toward targets, their shape before their mean."""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels import tracking as kernels
from synergy_kin.errors import MappingError
from synergy_kin.hands.points import PointSet
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Objective
from synergy_kin.solvers.tasks.task import Task, point_kinematics

__all__ = ["TrackingTask"]


class TrackingTask(Task):
    """Move the points toward targets (n, 3) [m, the hand's base frame], a ``gain`` share of the
    error each step: the error about the points' mean first, the mean's with ``center_weight``
    (a hand of other proportions often cannot follow both; the shape is what a grasp is). The
    rows are scaled so that the task is as well conditioned as the points' Jacobian
    (:func:`synergy_kin._kernels.tracking.tracking_task`).

    Parameters
    ----------
    center_weight
        Weight (> 0) of the mean's error against the shape's.
    gain
        The share of the error corrected per step, in (0, 1].
    points
        The points tracked (default: the state's own).
    """

    def __init__(
        self, center_weight: float = 1.0, gain: float = 1.0, points: PointSet | None = None
    ) -> None:
        if not (np.isfinite(center_weight) and center_weight > 0.0):
            raise MappingError(f"center_weight must be a finite number > 0, got {center_weight!r}")
        if not 0.0 < gain <= 1.0:
            raise MappingError(f"gain must be in (0, 1], got {gain!r}")
        self.center_weight, self.gain, self.points = float(center_weight), float(gain), points
        self.targets: np.ndarray | None = None

    def set_targets(self, targets: np.ndarray) -> None:
        """The targets (n, 3) [m, base frame] of the steps from now on."""
        self.targets = targets

    def objective(self, state: HandState, dt: float) -> Objective | None:
        if self.targets is None:
            return None
        points, J = point_kinematics(state, self.points)
        task, err = kernels.tracking_task(self.targets, points, J, self.center_weight, self.gain)
        return Objective(task, err / dt)
