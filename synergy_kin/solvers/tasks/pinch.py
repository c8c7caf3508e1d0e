"""A pinch closes: where the human's thumb and index tips come together, the robot's thumb and
index fingertips are pulled to touch (DexPilot's pinch property), the self-collision limit
keeping them from passing through each other.

The task is the distance between the two fingertips' collision geometry (the shapes on the links
their tip points are fixed to; coal's signed distance, the nearest pair of shapes), driven to
``gap`` [m]: one row ``d(distance)/dq`` and the rate ``(gap - distance) / dt``. Its weight rises
from 0, where the human's tips are ``release`` [m] apart (45 mm), to ``weight`` where they are
``grip`` [m] apart (30 mm) or closer (MediaPipe's tip landmarks come no closer than about 15 mm,
so a pinch is seen as an aperture under about 30 mm), so the robot closes smoothly as the human's
hand does and opens again with it.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Objective
from synergy_kin.solvers.tasks.task import Task

__all__ = ["PinchTask", "GRIP", "RELEASE", "GAP"]

#: The human aperture [m] at and below which the pinch pulls with its full weight.
GRIP = 0.03
#: The human aperture [m] at and above which it does not pull (a relaxed hand's is 50-80 mm).
RELEASE = 0.045
#: The gap [m] the robot's fingertips are pulled to (above the collision limit's margin).
GAP = 2e-3


class PinchTask(Task):
    """Pull the robot's ``thumb`` and ``index`` reference points' fingertip geometry to touch
    while the human pinches (see the module docstring).

    Parameters
    ----------
    robot
        The robot hand (its collision geometry gives the fingertips' shapes).
    thumb, index
        The robot's thumb and index reference points (indices).
    weight
        The task's weight at a full pinch, against the tracking's (whose rows are scaled to
        order one).
    grip, release, gap
        See the module docstring [m].
    """

    needs_collisions = True

    def __init__(
        self,
        robot: Hand,
        thumb: int,
        index: int,
        weight: float = 300.0,
        grip: float = GRIP,
        release: float = RELEASE,
        gap: float = GAP,
    ) -> None:
        if not (0.0 <= grip < release and gap >= 0.0 and weight >= 0.0):
            raise MappingError(
                f"pinch: give 0 <= grip < release and gap, weight >= 0; got grip {grip!r}, "
                f"release {release!r}, gap {gap!r}, weight {weight!r}"
            )
        self.robot, self.weight = robot, float(weight)
        self.grip, self.release, self.gap = float(grip), float(release), float(gap)
        model = robot.collision_model()
        frames = robot.reference_points
        self.pairs = model.pairs_between(
            model.point_geometries(frames[thumb].frame), model.point_geometries(frames[index].frame)
        )
        self.thumb, self.index = thumb, index
        self.activation = 0.0

    def set_human_aperture(self, aperture: float) -> None:
        """The human's thumb–index tip distance now [m] (NaN: unknown, no pull)."""
        if not math.isfinite(aperture):
            self.activation = 0.0
            return
        pull = (self.release - aperture) / (self.release - self.grip)
        self.activation = float(min(max(pull, 0.0), 1.0))

    def objective(self, state: HandState, dt: float) -> Objective | None:
        """The pinch's row at ``state``, or None while the human does not pinch."""
        if self.activation <= 0.0 or self.weight <= 0.0:
            return None
        near = state.pair_distances(self.pairs)
        if near:
            pd = min(near, key=lambda x: x.distance)
            row, distance = state.distance_jacobian(pd), pd.distance
        else:  # no geometry on a fingertip: its point
            n = state.hand.n_points
            J = state.jacobian.reshape(n, 3, -1)
            v = state.points[self.thumb] - state.points[self.index]
            distance = float(np.linalg.norm(v))
            row = (v / max(distance, 1e-12)) @ (J[self.thumb] - J[self.index])
        return Objective(row[None, :], np.array([(self.gap - distance) / dt]),
                         self.weight * self.activation)  # fmt: skip
