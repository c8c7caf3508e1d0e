"""Fitting the paradigmatic hand to a person's 21 keypoints: its joint angles, frame by frame.

The keypoints are expressed in the model's base frame through the model's own keypoint frame
(:func:`synergy_kin.human.landmarks.keypoint_frame` of its landmarks) and given the model's
proportions: each finger's landmarks are rebuilt from the model's own root of that finger (the
landmark its chain starts from, on the palm) outward along the person's bone directions with the
model's bone lengths. A person's fingers are not the model's fingers scaled, and MediaPipe's depth
varies their lengths frame to frame; the directions are what the joint angles set. Nor is a
person's palm the model's: on the shared video MediaPipe's thumb CMC lies 28 mm (median) from
where the model's thumb chain starts, and a finger rebuilt from the person's root hangs its every
landmark about that far from any the model can reach (the thumb's joints then run to their limits
trying). The joint angles then minimise the distance of all 21 landmarks by damped least squares,
a few Gauss-Newton steps per frame warm-started from the last frame's angles (the first frame,
from the open hand, many more), each step kept inside the joint limits.

The person's size against the model's (the median ratio of their bone lengths, fixed at the
first frame) is kept as :attr:`HandFit.scale`, for the points that are compared at the person's
size.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from synergy_kin._math import clip
from synergy_kin.errors import ConfigurationError
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.loading import load_hand
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.hands.state import HandState
from synergy_kin.human.landmarks import BONES, PARADIGMATIC_FRAMES, keypoint_frame
from synergy_kin.solvers.damping import Damping
from synergy_kin.solvers.dls import DlsSolver
from synergy_kin.solvers.solve import solve
from synergy_kin.solvers.tasks.points import PointsTask

__all__ = ["HandFit", "FIT_SOLVER"]

#: The fits' solver: damped least squares, each fit giving its damping.
FIT_SOLVER = DlsSolver()


class HandFit:
    """The paradigmatic hand fitted to keypoints.

    Parameters
    ----------
    iterations
        Gauss-Newton steps per frame, warm-started from the last.
    cold_iterations
        Steps for the first frame (from the open hand: no warm start to converge from).
    damping
        DLS damping [m].
    """

    def __init__(
        self, iterations: int = 2, damping: float = 5e-3, cold_iterations: int = 50
    ) -> None:
        #: the paradigmatic hand, its reference points the 21 landmarks (MediaPipe's order)
        self.hand: Hand = load_hand("paradigmatic").with_reference_points(PARADIGMATIC_FRAMES)
        self.landmarks = self.hand.reference_set
        self.iterations, self.cold_iterations = int(iterations), int(cold_iterations)
        self.damping = Damping.constant(damping)
        q_open = open_configuration(self.hand.lower, self.hand.upper)
        #: the model's state in the fit (its landmarks)
        self.state = HandState(self.hand, q_open, points=self.landmarks)
        model_points = self.state.points
        #: rows: the model's keypoint frame in its base coordinates
        self.frame = keypoint_frame(model_points)
        #: the rotation from the keypoint frame to the human's common hand frame
        #: (``common = keypoint_to_common @ kp``), through the model's ``hand_frame``
        self.keypoint_to_common = self.hand.hand_frame @ self.frame.T
        self._bones = np.array(
            [np.linalg.norm(model_points[b] - model_points[a]) for a, b in BONES]
        )
        # each finger's root (on the palm) and its bones outward: landmarks (5, 4), the model's
        # lengths of the bones (5, 3)
        self._fingers = np.array([[base + k for k in range(4)] for base in (1, 5, 9, 13, 17)])
        self._lengths = np.linalg.norm(np.diff(model_points[self._fingers], axis=1), axis=2)
        self.scale: float | None = None
        self.q = q_open
        #: the open hand [rad] (the first frame's start)
        self.q_open = q_open
        self._warm = False

    def reset(self) -> None:
        """Forget the person's scale and the warm start."""
        self.scale, self.q, self._warm = None, self.q_open.copy(), False

    def to_model(self, keypoints: np.ndarray) -> np.ndarray:
        """Keypoints (21, 3) in the keypoint frame -> the model's base frame, at the model's size
        (the scale fixed by the first call)."""
        if self.scale is None:
            bones = np.array([np.linalg.norm(keypoints[b] - keypoints[a]) for a, b in BONES])
            ratios = (bones / self._bones)[np.isfinite(bones)]  # a landmark may be lost
            ratio = float(np.median(ratios)) if ratios.size else float("nan")
            if not (np.isfinite(ratio) and ratio > 0):
                raise ConfigurationError("the first keypoint frame has no bone lengths to scale by")
            self.scale = ratio
        return (keypoints @ self.frame) / self.scale

    def proportioned(
        self, keypoints: np.ndarray, model_points: np.ndarray | None = None
    ) -> np.ndarray:
        """Keypoints (21, 3) in the model's base frame at the model's proportions: each finger
        rebuilt from the model's root of it (``model_points``: the model's landmarks now,
        default at the last fitted posture) along the person's bone directions with the model's
        bone lengths (a bone with a lost end keeps the person's)."""
        points = self.to_model(keypoints)
        if model_points is None:
            model_points = self.landmarks_at(self.q)
        fingers = self._fingers
        bones = np.diff(points[fingers], axis=1)  # (5, 3, 3)
        norms = np.linalg.norm(bones, axis=2, keepdims=True)
        safe = np.where(norms > 0, norms, 1.0)
        scaled = np.where(norms > 0, bones * (self._lengths[..., None] / safe), bones)
        out = points.copy()
        out[fingers[:, 0]] = model_points[fingers[:, 0]]
        out[fingers[:, 1:]] = model_points[fingers[:, :1]] + np.cumsum(scaled, axis=1)
        return out

    def landmarks_at(self, q: np.ndarray) -> np.ndarray:
        """The model's 21 landmarks (21, 3) [m, its base frame] at ``q`` [rad] (the fit's state
        moved there)."""
        self.state.update(q)
        return self.state.points

    @contextmanager
    def alone(self) -> Iterator[None]:
        """Fits of a frame on its own (a calibration frame) inside: the fit starts afresh (its
        own scale, from the open hand), and the frame-by-frame state is back as it was after."""
        state = self.scale, self.q, self._warm
        try:
            self.reset()
            yield
        finally:
            self.scale, self.q, self._warm = state

    def fit_posture(self, keypoints: np.ndarray) -> np.ndarray:
        """Joint angles [rad] fitted to one frame ``keypoints`` (21, 3) on its own (a
        calibration frame), at its own scale; the frame-by-frame state is left as it was."""
        with self.alone():
            return self.fit(keypoints)[0]

    def fit(self, keypoints: np.ndarray) -> tuple[np.ndarray, float]:
        """Joint angles [rad] of the paradigmatic hand fitted to ``keypoints`` (21, 3), and the
        RMS landmark distance left [m, model size] (by the last step's linear model: one
        kinematics call fewer per frame)."""
        hand, q, state = self.hand, self.q, self.state
        task = PointsTask(self.proportioned(keypoints, self.landmarks_at(q)))
        error = np.zeros(3 * len(self.landmarks))
        for step in range(self.iterations if self._warm else self.cold_iterations):
            if step:
                state.update(q)
            error = task.error(state)
            step_q = solve(state, [task], (), 1.0, FIT_SOLVER, damping=self.damping).qdot
            q_next = clip(q + step_q, hand.lower, hand.upper)
            error = error - state.jacobian @ (q_next - q)
            q = q_next
        self.q, self._warm = q, True
        return q, float(np.sqrt(np.mean(np.sum(error.reshape(-1, 3) ** 2, axis=1))))
