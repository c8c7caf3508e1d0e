"""A tracking step whose limits' rows cannot be met within the joint limits is not solved
silently without them: it is counted, the first one warned about, and a run records the count."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human import synthetic_recording
from synergy_kin.human.tracking import ObjectTracker
from synergy_kin.solvers import make_solver
from synergy_kin.solvers.limits import Limit, LimitStep
from synergy_kin.solvers.problem import Constraint


class Beyond(Limit):
    """Asks joint 0 to move faster than its velocity limit: no step can."""

    def step(self, state, dt):  # noqa: ANN001
        limit = float(state.hand.velocity_limit[0])
        return LimitStep(rows=Constraint(-np.eye(state.hand.nq)[:1], np.array([-2.0 * limit])))


def test_steps_whose_rows_cannot_be_met_are_counted_and_the_first_warned():
    robot = sk.load_hand("modular")
    tracker = ObjectTracker(robot, make_solver("qp"), limits=[Beyond()])
    points = robot.positions(robot.start)
    tracker.calibrate(points @ robot.hand_frame.T, robot.start)
    targets = tracker.targets(points @ robot.hand_frame.T)
    with pytest.warns(sk.SynergyKinWarning, match="could not be kept") as caught:
        q = tracker.step(targets, robot.start, 1 / 30)
        q = tracker.step(targets, q, 1 / 30)
    assert tracker.infeasible == 2 and len(caught) == 1
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)  # the joint limits kept
    tracker.reset()
    assert tracker.infeasible == 0


def test_a_run_records_its_infeasible_steps():
    kp, _ = synthetic_recording("pinch", seconds=0.3, dropped=0.0)
    r = sk.Retargeter("allegro_right")
    with warnings.catch_warnings():
        warnings.simplefilter("error", sk.SynergyKinWarning)  # none on a motion that fits
        traj = r.run(kp)
    assert traj.meta["infeasible_steps"] == r.infeasible == 0
