"""What a retargeting takes: one frame, or a recording, of keypoints or joint angles, checked and
told apart once (its input kind)."""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.human.frames import check_frame_sizes
from synergy_kin.human.landmarks import N_LANDMARKS
from synergy_kin.human.recording import Recording, check_angles, check_keypoints, frame_times
from synergy_kin.human.sources.tracked import TrackedRecording

__all__ = ["frame_input", "run_input"]


def frame_input(frame: np.ndarray, n_joints: int) -> tuple[np.ndarray, str]:
    """One frame, keypoints (21, 3) or (63,) [m] or ``n_joints`` joint angles [rad], as a float
    array and its kind (``"keypoints"``, ``"angles"``); a keypoint frame's units checked."""
    arr = np.asarray(frame, dtype=float)
    arr = arr.reshape(N_LANDMARKS, 3) if arr.shape == (3 * N_LANDMARKS,) else arr
    kind = {(N_LANDMARKS, 3): "keypoints", (n_joints,): "angles"}.get(arr.shape)
    if kind is None:
        raise ConfigurationError(
            f"a frame has shape {arr.shape}; give 21 keypoints (21, 3) [m] or {n_joints} joint "
            "angles [rad]"
        )
    if kind == "keypoints":
        check_frame_sizes(arr[None], "a keypoint frame")
    return arr, kind


def run_input(
    frames: np.ndarray | Recording | TrackedRecording,
    fps: float | None,
    t: np.ndarray | None,
    n_joints: int,
    default_fps: float,
) -> tuple[np.ndarray, str, np.ndarray]:
    """A recording's frames (keypoints (T, 21, 3) or (T, 63) [m], joint angles (T, n_joints)
    [rad], a :class:`~synergy_kin.Recording` or a video's tracked recording, whose times are
    taken), their kind and their times [s] (``t``, else ``fps``, else the recording's, else
    ``default_fps``), every frame checked."""
    if isinstance(frames, Recording | TrackedRecording):
        if t is None and fps is None:
            t = frames.t
        frames = frames.frames if isinstance(frames, Recording) else frames.keypoints
    arr = np.asarray(frames, dtype=float)
    keypoints = arr.ndim == 3 or (arr.ndim == 2 and arr.shape[1] == 3 * N_LANDMARKS)
    arr = check_keypoints(arr) if keypoints else check_angles(arr, n_joints)
    rate = fps if fps is not None or t is not None else default_fps
    return arr, "keypoints" if keypoints else "angles", frame_times(len(arr), rate, t, "frames")
