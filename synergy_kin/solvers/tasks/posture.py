"""A posture task (a pull toward a configuration) and a damping task (against any motion)."""

from __future__ import annotations

import numpy as np

from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Objective
from synergy_kin.solvers.tasks.task import Task

__all__ = ["PostureTask", "DampingTask"]


class PostureTask(Task):
    """``weight |q̇ dt - (posture - q)|²``: toward ``posture`` [rad, hand order].

    Parameters
    ----------
    posture
        The configuration pulled toward [rad].
    weight
        The task's weight [per rad², against the other tasks' units].
    """

    def __init__(self, posture: np.ndarray, weight: float = 1.0) -> None:
        self.posture, self.weight = np.asarray(posture, dtype=float), float(weight)

    def objective(self, state: HandState, dt: float) -> Objective | None:
        n = state.q.shape[0]
        return Objective(np.eye(n), (self.posture - state.q) / dt, self.weight)


class DampingTask(Task):
    """``weight |q̇|²``: against any motion (pink's ``DampingTask``; a solve's ``damping`` is the
    same term in every solve, raised near singular configurations).

    Parameters
    ----------
    weight
        The task's weight.
    """

    def __init__(self, weight: float = 1.0) -> None:
        self.weight = float(weight)

    def objective(self, state: HandState, dt: float) -> Objective | None:
        n = state.q.shape[0]
        return Objective(np.eye(n), np.zeros(n), self.weight)
