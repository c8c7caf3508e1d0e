"""The calibration pair of a retargeting: the hands' scale, and the robot's posture that
corresponds to the human's at the calibration.

Two hands correspond when their fingertips make the same shape at the hands' scale: the robot's
points ``Q_i(q0)`` at ``t + k P0_i`` for the human's calibration points ``P0_i`` (paired finger
by finger), some offset ``t`` between the wrist and the robot's base. :func:`fit_posture` finds
that posture within the joint limits (least squares, the offset free, a weak pull toward the
middle of the ranges to choose among postures that fit alike); :func:`hand_scale` gives ``k`` as
the ratio of the paired fingers' lengths, robot against human, each finger straight along its own
chain of joints. With that pair the object's motion carries the robot's points from where the
human's are, at the robot's size, instead of from a posture chosen for the robot alone (its start,
mid-range), which a real hand's shape rarely matches.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.hands.fingers import name_fingers
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.hands.state import HandState
from synergy_kin.human.landmarks import N_LANDMARKS
from synergy_kin.solvers.damping import Damping
from synergy_kin.solvers.dls import DlsSolver
from synergy_kin.solvers.solve import solve
from synergy_kin.solvers.tasks.points import ShapeTask
from synergy_kin.solvers.tasks.posture import PostureTask

__all__ = [
    "FINGER_LANDMARKS",
    "human_finger_lengths",
    "robot_finger_lengths",
    "hand_scale",
    "paired_scale",
    "fit_posture",
]

#: Each finger's landmarks from its base to its tip (MediaPipe order).
FINGER_LANDMARKS: dict[str, tuple[int, ...]] = {
    "thumb": (1, 2, 3, 4),
    "index": (5, 6, 7, 8),
    "middle": (9, 10, 11, 12),
    "ring": (13, 14, 15, 16),
    "little": (17, 18, 19, 20),
}
#: The pull toward the middle of the joint ranges, against the fit's [m² per rad²].
POSTURE_WEIGHT = 1e-6
#: The fit's damping [m]: a floor under the posture's pull.
FIT_DAMPING = Damping.constant(np.sqrt(1e-9))
_SOLVER = DlsSolver()


def human_finger_lengths(keypoints: np.ndarray, fingers: Sequence[str | None]) -> np.ndarray:
    """Each named finger's length [m]: the sum of its bones (21 landmarks (21, 3) or a recording
    (T, 21, 3), the median over its frames); NaN for an unnamed finger."""
    kp = np.asarray(keypoints, dtype=float).reshape(-1, N_LANDMARKS, 3)
    out = np.full(len(fingers), np.nan)
    for k, name in enumerate(fingers):
        chain = FINGER_LANDMARKS.get(name or "")
        if chain is None:
            continue
        bones = np.linalg.norm(np.diff(kp[:, list(chain)], axis=1), axis=2).sum(axis=1)
        if np.isfinite(bones).any():
            out[k] = float(np.nanmedian(bones))
    return out


def robot_finger_lengths(robot: Hand) -> np.ndarray:
    """Each reference point's finger length [m]: from the first joint of its own chain through
    the chain's joints to the point, at the open posture (NaN for a point on no finger)."""
    named = name_fingers(robot)
    model = robot.model
    state = HandState(robot, open_configuration(robot.lower, robot.upper))
    data = state.data
    base_rot, base_pos = robot.base_pose
    points = state.points @ base_rot.T + base_pos
    out = np.full(robot.n_points, np.nan)
    for i, ref in enumerate(robot.reference_points):
        joint = str(model.names[model.frames[model.getFrameId(ref.frame)].parentJoint])
        finger = named.of_joint(joint)
        if finger is None:
            continue
        chain = [data.oMi[model.getJointId(j)].translation for j in finger.joints]
        path = np.vstack([*chain, points[i]])
        out[i] = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
    return out


def paired_scale(
    robot_lengths: np.ndarray, landmarks: np.ndarray, fingers: Sequence[str | None]
) -> float | None:
    """The robot's size against the human's by their paired fingers (:func:`hand_scale`: the
    robot's finger lengths ``robot_lengths`` against those of the human ``landmarks`` (21, 3),
    ``fingers`` the human finger of each robot point), None when no finger pairs (then the
    enclosing spheres' ratio, the paper's k_sc, is taken)."""
    try:
        return hand_scale(robot_lengths, human_finger_lengths(landmarks, fingers))
    except MappingError:
        return None


def hand_scale(robot_lengths: np.ndarray, human_lengths: np.ndarray) -> float:
    """The robot's size against the human's: the mean ratio of the paired fingers' lengths (the
    fingers both hands have)."""
    ratio = np.asarray(robot_lengths, float) / np.asarray(human_lengths, float)
    ratio = ratio[np.isfinite(ratio) & (ratio > 0)]
    if ratio.size == 0:
        raise MappingError(
            "no finger of the robot pairs with a human finger to measure the hands' scale; "
            "give the scale (RetargetConfig.scale, --scale)"
        )
    return float(np.mean(ratio))


def fit_posture(
    robot: Hand,
    targets: np.ndarray,
    q_init: np.ndarray | None = None,
    iterations: int = 200,
    tolerance: float = 1e-7,
) -> tuple[np.ndarray, np.ndarray, float]:
    """The robot posture whose reference points best match ``targets`` (n, 3) [m, the robot's
    base frame] up to an offset, within the joint limits.

    Gauss-Newton steps (damped, each clipped to the limits) on ``sum |Q_i(q) - t - T_i|²`` with
    the offset ``t`` the mean misfit, plus :data:`POSTURE_WEIGHT` times the squared distance
    from the middle of the ranges, from ``q_init`` (default: the robot's start).

    Returns
    -------
    (q, t, rms)
        The posture [rad], the offset [m] and the RMS misfit of the points [m].
    """
    targets = np.asarray(targets, dtype=float)
    if targets.shape != (robot.n_points, 3) or not np.isfinite(targets).all():
        raise MappingError(
            f"posture targets have shape {targets.shape}; give {robot.n_points} finite points"
        )
    middle = 0.5 * (robot.lower + robot.upper)
    q = robot.clip(np.asarray(robot.start if q_init is None else q_init, dtype=float))
    state = HandState(robot, q)
    shape = ShapeTask(targets)
    tasks = [shape, PostureTask(middle, POSTURE_WEIGHT)]
    for _ in range(iterations):
        state.update(q)
        step = solve(state, tasks, (), 1.0, _SOLVER, damping=FIT_DAMPING).qdot
        new = robot.clip(q + step)
        if np.max(np.abs(new - q)) < tolerance:
            q = new
            break
        q = new
    state.update(q)
    misfit, offset = shape.misfit(state)
    rms = float(np.sqrt(np.mean(np.sum(misfit**2, axis=1))))
    return q, offset, rms
