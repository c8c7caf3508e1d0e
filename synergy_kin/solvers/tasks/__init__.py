"""Tasks of a solve, one a module: each gives a least-squares objective from the hand's state."""

from synergy_kin.solvers.tasks.pinch import PinchTask
from synergy_kin.solvers.tasks.points import PointsTask, ShapeTask
from synergy_kin.solvers.tasks.posture import DampingTask, PostureTask
from synergy_kin.solvers.tasks.task import Task
from synergy_kin.solvers.tasks.tracking import TrackingTask
from synergy_kin.solvers.tasks.velocity import VelocityTask

__all__ = [
    "DampingTask",
    "PinchTask",
    "PointsTask",
    "PostureTask",
    "ShapeTask",
    "Task",
    "TrackingTask",
    "VelocityTask",
]
