"""Points pulled to targets (each on its own), or their shape to the targets' (up to an offset)."""

from __future__ import annotations

import numpy as np

from synergy_kin.hands.points import PointSet
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Objective
from synergy_kin.solvers.tasks.task import Task, point_kinematics

__all__ = ["PointsTask", "ShapeTask"]


class PointsTask(Task):
    """``|J q̇ dt - (targets - points)|²``: each point toward its target (n, 3) [m, base
    frame] in one step (a Gauss-Newton step of a fit, with ``dt = 1``).

    Parameters
    ----------
    targets
        The targets (n, 3) or (3n,) [m]; :meth:`set_targets` changes them.
    weight
        The task's weight.
    points
        The points (default: the state's own).
    """

    def __init__(
        self, targets: np.ndarray | None = None, weight: float = 1.0,
        points: PointSet | None = None,
    ) -> None:  # fmt: skip
        self.weight, self.points = float(weight), points
        self.targets = None if targets is None else np.asarray(targets, dtype=float).reshape(-1)

    def set_targets(self, targets: np.ndarray) -> None:
        """The targets (n, 3) or (3n,) [m] from now on."""
        self.targets = np.asarray(targets, dtype=float).reshape(-1)

    def error(self, state: HandState) -> np.ndarray:
        """``targets - points`` at ``state`` (3n,) [m]."""
        assert self.targets is not None
        return self.targets - point_kinematics(state, self.points)[0].reshape(-1)

    def objective(self, state: HandState, dt: float) -> Objective | None:
        if self.targets is None:
            return None
        J = point_kinematics(state, self.points)[1]
        error = self.error(state)
        return Objective(J, error if dt == 1.0 else error / dt, self.weight)  # a fit's dt is 1


class ShapeTask(Task):
    """The points' shape toward the targets' (n, 3) [m, base frame]: each point toward its
    target up to one offset common to all (the mean misfit), which the rows leave free.

    Parameters
    ----------
    targets
        The targets (n, 3) [m].
    weight
        The task's weight.
    points
        The points (default: the state's own).
    """

    def __init__(
        self, targets: np.ndarray, weight: float = 1.0, points: PointSet | None = None
    ) -> None:
        self.targets = np.asarray(targets, dtype=float)
        self.weight, self.points = float(weight), points

    def misfit(self, state: HandState) -> tuple[np.ndarray, np.ndarray]:
        """The points' misfit (n, 3) [m] less its mean, and the mean (the offset)."""
        points = point_kinematics(state, self.points)[0]
        misfit = points - self.targets
        offset = misfit.mean(axis=0)
        return misfit - offset, offset

    def objective(self, state: HandState, dt: float) -> Objective | None:
        J = point_kinematics(state, self.points)[1]
        shape, _ = self.misfit(state)
        n = shape.shape[0]
        # the offset follows the points: the rigid translation projected out of J's rows
        Js = J.reshape(n, 3, -1)
        Jc = (Js - Js.mean(axis=0)).reshape(3 * n, -1)
        return Objective(Jc, -shape.reshape(-1) / dt, self.weight)
