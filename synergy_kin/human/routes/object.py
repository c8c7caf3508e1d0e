"""The object route (no human model): the human virtual object is fitted to measured keypoints
(by default the fingertips), and the robot's reference points track where its motion since the
calibration carries them (:mod:`synergy_kin.human.tracking`).

The points are the person's own, at the person's size; the paradigmatic hand enters only for a
named calibration's posture, scaled to the person by bone lengths (:meth:`HandFit.to_model
<synergy_kin.human.hand_fit.HandFit.to_model>`, fixed at the first frame that asks).
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.tracking import usable_points
from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP
from synergy_kin.human.routes.route import Route, register_route

__all__ = ["COINCIDENT", "ObjectRoute"]

#: Points closer together than this [m] are one point: no object, the frame is held.
COINCIDENT = 1e-6


@register_route
class ObjectRoute(Route):
    """Keypoints to the human object directly (see the module docstring)."""

    name = "object"
    inputs = ("keypoints",)

    @classmethod
    def refusal(cls, kind: str) -> str:
        return "joint angles take the synergies route: Retargeter(robot, route='synergies')"

    def points(self, frame: np.ndarray) -> np.ndarray | None:
        human = self.human
        points = np.ascontiguousarray(human.tracked_points(frame))
        if not usable_points(points, COINCIDENT):
            return None  # lost, or a tracker's glitch that put every point at one place
        return human.common(points)

    def person_scale(self, frame: np.ndarray) -> float:
        fit = self.human.fit
        if fit.scale is None:
            fit.to_model(self.human.keypoints(frame))
        return float(fit.scale or 1.0)

    def posture_points(self, q: np.ndarray, frame: np.ndarray) -> np.ndarray:
        return self.human.model_points(q, self.person_scale(frame))

    def keypoint_frame_points(self, keypoints: np.ndarray) -> np.ndarray:
        return self.human.common(np.ascontiguousarray(self.human.tracked_points(keypoints)))

    def aperture(self, frame: np.ndarray, points: np.ndarray) -> float:
        return math.dist(frame[THUMB_TIP], frame[INDEX_TIP])

    def reset(self) -> None:
        self.human.fit.reset()

    def landmarks(self, frames: np.ndarray, fields: dict[str, np.ndarray]) -> np.ndarray:
        return np.array([self.human.keypoints(k) for k in frames])
