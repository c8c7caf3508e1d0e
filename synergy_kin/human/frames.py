"""One tracked frame of a human hand, and the checks of keypoints: shape, finiteness, units.

A :class:`Frame` is what a source (a video, a camera, a file) yields for one image: its time, the
21 keypoints in the keypoint frame of :mod:`synergy_kin.human.landmarks` (metres, origin at the
wrist), the landmarks in the image (pixels, for drawing), which hand it is and how sure the
tracker is. A frame where no hand was found has ``detected`` False and NaN keypoints.

The checks are shared with whole recordings (:func:`synergy_kin.human.recording.check_keypoints`)
so that one frame and a recording are judged by the same rules: (21, 3) per frame, no inf, a
hand's size (wrist to the middle finger's MCP) inside :data:`HAND_SIZE_RANGE`, else the keypoints
are in other units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.human.landmarks import N_LANDMARKS

__all__ = [
    "HAND_SIZE_RANGE",
    "TYPICAL_HAND_SIZE",
    "OTHER_UNITS",
    "HANDEDNESS",
    "Frame",
    "hand_size",
    "units_of",
    "check_hand_size",
    "check_frame_sizes",
    "keypoint_frames",
    "check_frame",
]

#: Plausible wrist-to-middle-MCP distances [m]: a hand outside is in other units.
HAND_SIZE_RANGE = (0.02, 0.4)
#: An adult's wrist-to-middle-MCP distance [m] (its hand about 0.19 m from wrist to middle tip):
#: the size that tells which units a hand outside :data:`HAND_SIZE_RANGE` is in.
TYPICAL_HAND_SIZE = 0.09
#: The units keypoints are given in instead of metres, and how many of each make a metre.
OTHER_UNITS: tuple[tuple[str, float], ...] = (("centimetres", 100.0), ("millimetres", 1000.0))
#: The values of :attr:`Frame.handedness`: a right hand, a left hand, unknown (no hand).
HANDEDNESS: tuple[str, ...] = ("right", "left", "")


def _nan(*shape: int) -> np.ndarray:
    return np.full(shape, np.nan)


@dataclass(frozen=True)
class Frame:
    """One tracked frame.

    Attributes
    ----------
    t
        Time [s] of the image, from the source's clock (a file's timestamps, a camera's grab).
    keypoints
        (21, 3) [m], MediaPipe order, in the keypoint frame (origin at the wrist, z to the middle
        finger's MCP, y toward the index side, x = y × z); a left hand is given mirrored into a
        right one (:func:`~synergy_kin.human.landmarks.mirror_left`). NaN when no hand.
    image_landmarks
        (21, 2) [px]: the landmarks' columns and rows in the image; NaN when no hand.
    wrist_rotation
        (3, 3): the keypoint frame's axes (rows x, y, z) in the tracker's coordinates (MediaPipe's
        world frame: camera axes, x right, y down, z away from the camera), before a left hand's
        mirroring; NaN when no hand.
    handedness
        ``"right"``, ``"left"`` (the person's hand) or ``""`` (no hand).
    score
        The tracker's confidence in the handedness, 0-1 (0 when no hand).
    detected
        Whether a hand was found (and its palm gave a wrist frame).
    index
        The image's number in its source (a camera's count includes the images it dropped).
    """

    t: float
    keypoints: np.ndarray = field(default_factory=lambda: _nan(N_LANDMARKS, 3))
    image_landmarks: np.ndarray = field(default_factory=lambda: _nan(N_LANDMARKS, 2))
    wrist_rotation: np.ndarray = field(default_factory=lambda: _nan(3, 3))
    handedness: str = ""
    score: float = 0.0
    detected: bool = False
    index: int = -1

    def __post_init__(self) -> None:
        if self.keypoints.shape != (N_LANDMARKS, 3):
            raise ConfigurationError(
                f"a frame's keypoints have shape {self.keypoints.shape}; give (21, 3) [m]"
            )
        if self.image_landmarks.shape != (N_LANDMARKS, 2):
            raise ConfigurationError(
                f"a frame's image landmarks have shape {self.image_landmarks.shape}; give "
                "(21, 2) [px]"
            )
        if self.wrist_rotation.shape != (3, 3):
            raise ConfigurationError(
                f"a frame's wrist rotation has shape {self.wrist_rotation.shape}; give (3, 3)"
            )
        if self.handedness not in HANDEDNESS:
            raise ConfigurationError(
                f"handedness {self.handedness!r} is not 'right', 'left' or '' (no hand)"
            )
        if not math.isfinite(self.t):
            raise ConfigurationError(f"a frame's time is {self.t}; give a finite time [s]")

    @classmethod
    def lost(cls, t: float, index: int = -1) -> Frame:
        """A frame at time ``t`` [s] in which no hand was found."""
        return cls(t=float(t), index=index)


def hand_size(keypoints: np.ndarray) -> np.ndarray:
    """The hand's size [m] of keypoints (..., 21, 3): the wrist-to-middle-MCP distance (NaN where
    either point is missing)."""
    arr = np.asarray(keypoints, dtype=float)
    return np.linalg.norm(arr[..., 9, :] - arr[..., 0, :], axis=-1)


def units_of(size: float) -> tuple[str, float] | None:
    """The units a hand of ``size`` (wrist to middle MCP, in the keypoints' own units) is given
    in, when it is not metres: of the units in :data:`OTHER_UNITS` that bring it inside
    :data:`HAND_SIZE_RANGE`, the one that brings it nearest (by ratio) to
    :data:`TYPICAL_HAND_SIZE`; None when none does (or it is in metres already).

    Parameters
    ----------
    size
        The wrist-to-middle-MCP distance, in the keypoints' units.

    Returns
    -------
    tuple of (str, float) or None
        The units' name and how many of them make a metre.
    """
    lo, hi = HAND_SIZE_RANGE
    if lo <= size <= hi or not size > 0:
        return None
    fits = [(name, per_m) for name, per_m in OTHER_UNITS if lo <= size / per_m <= hi]
    if not fits:
        return None
    return min(fits, key=lambda unit: abs(math.log(size / unit[1] / TYPICAL_HAND_SIZE)))


def check_hand_size(size: float, source: str) -> None:
    """Raise the units error when a hand of ``size`` [m] (wrist to middle MCP) is outside
    :data:`HAND_SIZE_RANGE`, naming the units it looks like (:func:`units_of`) and the factor
    that makes metres of them."""
    lo, hi = HAND_SIZE_RANGE
    if not lo <= size <= hi:
        units = units_of(size)
        if units is None:
            hint = "other units: give metres"
        else:
            name, per_m = units
            hint = f"{name} ({size / per_m:.3g} m once divided by {per_m:g}): divide by {per_m:g}"
        raise ConfigurationError(
            f"{source}: the hand is {size:.3g} m from wrist to middle knuckle, expected "
            f"{lo}-{hi} m; the keypoints look like {hint}"
        )


def check_frame_sizes(frames: np.ndarray, source: str) -> None:
    """:func:`check_hand_size` of every keypoint frame (T, 21, 3) that has the points that size
    a hand, at once: the first outside :data:`HAND_SIZE_RANGE` raises, named by its index when
    there are several."""
    sizes = hand_size(frames)
    lo, hi = HAND_SIZE_RANGE
    bad = np.flatnonzero(np.isfinite(sizes) & ((sizes < lo) | (sizes > hi)))
    if bad.size:
        i = int(bad[0])
        check_hand_size(float(sizes[i]), source if len(frames) == 1 else f"{source} {i}")


def _of_21(n: int) -> str:
    return f"{n} of {N_LANDMARKS} landmarks {'is' if n == 1 else 'are'}"


def keypoint_frames(values: object, source: str = "keypoints") -> np.ndarray:
    """Keypoints as a float array (T, 21, 3), from (T, 21, 3), (T, 63), (21, 3) or (63,); checked
    for shape and inf (NaN marks a lost hand and is kept)."""
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ConfigurationError(f"{source} are not numbers; give (T, 21, 3) positions") from None
    if arr.shape == (3 * N_LANDMARKS,):
        arr = arr.reshape(N_LANDMARKS, 3)
    if arr.ndim == 2 and arr.shape[1] == 3 * N_LANDMARKS:
        arr = arr.reshape(-1, N_LANDMARKS, 3)
    if arr.ndim == 2 and arr.shape == (N_LANDMARKS, 3):
        arr = arr[None]
    if arr.ndim != 3 or arr.shape[1:] != (N_LANDMARKS, 3) or arr.shape[0] < 1:
        raise ConfigurationError(
            f"{source} have shape {arr.shape}; give (T, 21, 3): 21 landmarks (MediaPipe order) "
            "per frame, x y z [m]"
        )
    if np.any(np.isinf(arr)):
        raise ConfigurationError(f"{source} contain inf; give finite values (NaN for a lost hand)")
    return arr


def check_frame(keypoints: object, source: str = "keypoints") -> np.ndarray:
    """One frame's keypoints as a float array (21, 3) [m], checked: the shape, finite or all NaN
    (a lost hand), and a hand's size in metres (:data:`HAND_SIZE_RANGE`)."""
    arr = keypoint_frames(keypoints, source)
    if arr.shape[0] != 1:
        raise ConfigurationError(f"{source} hold {arr.shape[0]} frames; give one frame (21, 3) [m]")
    frame = arr[0]
    lost = np.isnan(frame)
    if lost.all():
        return frame
    if lost.any():
        raise ConfigurationError(
            f"{source}: {_of_21(int(lost.any(axis=1).sum()))} NaN; give a whole "
            "frame, or all NaN for a lost hand"
        )
    check_hand_size(float(hand_size(frame)), source)
    return frame
