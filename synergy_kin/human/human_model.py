"""The person's hand as a retargeting sees it: the paradigmatic hand fitted to the keypoints, the
keypoints' own frame, the landmarks tracked, and the synergies' mean posture.

Every route of the :class:`~synergy_kin.Retargeter` works through one :class:`HumanModel`: it
turns a frame's keypoints into the keypoint frame (a given rotation, a left hand mirrored), picks
the tracked landmarks and expresses them in the human's common hand frame, and places the
paradigmatic hand's tracked landmarks at a posture, at a size.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._math import rotation as as_rotation
from synergy_kin.errors import MappingError
from synergy_kin.hands.loading import load_hand
from synergy_kin.hands.state import HandState
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import N_LANDMARKS, PARADIGMATIC_FRAMES, mirror_left
from synergy_kin.synergies.arrays import synergy_arrays
from synergy_kin.synergies.basis import SynergyBasis
from synergy_kin.synergies.default import default_synergies

__all__ = ["HumanModel", "human_synergies", "keypoint_rotation", "landmark_indices"]


def human_synergies(synergies: Any, path: str | None) -> tuple[np.ndarray, np.ndarray]:
    """The synergy basis of the paradigmatic hand, ``S`` (nq, K) and its mean posture [rad]
    inside the joint limits: ``synergies`` (a basis or arrays), else the basis file ``path``,
    else :func:`synergy_kin.default_synergies`."""
    model = load_hand("paradigmatic")
    if synergies is None or isinstance(synergies, str | Path):
        synergies = SynergyBasis.load(path) if path is not None else default_synergies()
    S, mean = synergy_arrays(synergies, model)
    mean = model.start if mean is None else mean
    return S, np.clip(np.asarray(mean, dtype=float), model.lower, model.upper)


def keypoint_rotation(rotation: Sequence[Any] | np.ndarray | None) -> np.ndarray | None:
    """A rotation given as 9 numbers (row by row) or a 3 x 3 matrix, checked; None for none."""
    if rotation is None:
        return None
    flat = np.asarray(rotation, dtype=float).reshape(-1)
    R = as_rotation(flat.reshape(3, 3) if flat.size == 9 else flat)
    if R is None:
        raise MappingError("the keypoint rotation must be a 3 x 3 rotation matrix (det +1)")
    return R


def landmark_indices(indices: object) -> np.ndarray:
    """Two or more distinct landmark indices 0-20 as an int array, or a :class:`MappingError`."""
    try:
        arr = np.array(list(indices), dtype=np.int64)  # type: ignore[call-overload]
    except (TypeError, ValueError):
        arr = np.zeros(0, dtype=int)
    if arr.ndim != 1 or arr.size < 2 or arr.min() < 0 or arr.max() >= N_LANDMARKS:
        raise MappingError(f"human keypoints {indices!r} must be two or more landmark indices 0-20")
    if len(set(arr.tolist())) != arr.size:
        raise MappingError(f"human keypoints {arr.tolist()} repeat a landmark; list each once")
    return arr


class HumanModel:
    """The person's hand: the paradigmatic hand, its fit, the keypoints' frame.

    Parameters
    ----------
    tracked
        The landmarks tracked (indices 0-20), in the order of the human points.
    mean
        The synergies' mean posture [rad] (the paradigmatic hand's joint order).
    rotation
        The rotation (3, 3) from the keypoints' frame to the keypoint frame, or None.
    left
        The keypoints are a left hand's (mirrored into a right one).
    """

    def __init__(
        self, tracked: np.ndarray, mean: np.ndarray, rotation: np.ndarray | None, left: bool
    ) -> None:
        self.fit = HandFit()
        self.hand = self.fit.hand
        self.tracked = landmark_indices(tracked)
        self.mean = mean
        self.rotation, self.left = rotation, left
        #: keypoint frame -> the human's common frame (row vectors: ``common = kp @ G``)
        self.to_common = np.ascontiguousarray(self.fit.keypoint_to_common.T)
        points = self.hand.point_set([PARADIGMATIC_FRAMES[i] for i in self.tracked])
        self._state = HandState(self.hand, points=points)

    def keypoints(self, frame: np.ndarray) -> np.ndarray:
        """A frame's keypoints (..., 21, 3) in the keypoint frame, as a right hand's."""
        kp = frame if self.rotation is None else frame @ self.rotation.T
        return mirror_left(kp) if self.left else kp

    def tracked_points(self, frame: np.ndarray) -> np.ndarray:
        """The tracked landmarks of a keypoint frame (n, 3) [m], in the keypoint frame."""
        return self.keypoints(frame)[self.tracked]

    def common(self, points: np.ndarray) -> np.ndarray:
        """Points (n, 3) of the keypoint frame in the common frame (contiguous)."""
        return np.ascontiguousarray(points @ self.to_common)

    def open_landmarks(self, scale: float) -> np.ndarray:
        """The paradigmatic hand's 21 landmarks (21, 3) [m] open (the fit's start), ``scale``
        times its size, in its base frame."""
        return self.fit.landmarks_at(self.fit.q_open) * scale

    def model_points(self, q: np.ndarray, scale: float) -> np.ndarray:
        """The paradigmatic hand's tracked landmarks at ``q`` [rad], ``scale`` times its size, in
        the common frame (n, 3) [m]."""
        self._state.update(q)
        return np.ascontiguousarray((self._state.points * scale) @ self.hand.hand_frame.T)
