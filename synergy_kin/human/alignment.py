"""A tracked hand's landmarks in the wrist's keypoint frame, and the hand's side from its shape.

A tracker gives 21 landmarks in its own frame (MediaPipe's world landmarks: metres, about the hand's
centre, camera axes). :func:`to_wrist_frame` expresses them in the keypoint frame of
:mod:`synergy_kin.human.landmarks`, estimated on each frame from the palm: origin at the wrist (0),
z toward the middle finger's MCP (9), y from the little finger's MCP (17) toward the index
finger's (5) made orthogonal to z, x = y × z (:func:`~synergy_kin.human.landmarks.keypoint_frame`).
The rotation is a continuous function of those four points wherever the palm spans a plane, so it
follows the hand without flips; a palm that does not (the MCP row along the wrist-middle line, or
points that coincide) gives no frame (None): the frame is lost, never a NaN rotation. A left hand
is mirrored into a right one (x -> -x), as the rest of the library expects.

The side of a hand is read from its keypoints (:func:`hand_side`): in the keypoint frame the
thumb's base (CMC and MCP, landmarks 1 and 2) lies on the palm's side, +x for a right hand and -x
for a left one (x = y × z flips with the hand). On the shared video (a right hand, 621 frames) it
is +0.087 to +0.29 hand sizes (median 0.22), never below; a hand given as the wrong side shows as
the other. The thumb of a flat hand lies near the palm plane (the synthetic recordings of the
paradigmatic hand, 2 mm noise: -0.09 to +0.24), so a frame within :data:`SIDE_MARGIN` of it
decides nothing and a recording's side is that of two thirds of the frames that decide.
"""

from __future__ import annotations

import warnings

import numpy as np

from synergy_kin.errors import SynergyKinWarning
from synergy_kin.human.landmarks import keypoint_frame, mirror_left

__all__ = [
    "MIN_PALM_SINE",
    "SIDE_MARGIN",
    "palm_rotation",
    "align",
    "to_wrist_frame",
    "thumb_side",
    "hand_side",
    "warn_if_left",
]

#: The palm gives no frame when the MCP row (little to index) makes an angle whose sine is below
#: this with the wrist-to-middle-MCP line (about 11.5 degrees; on the shared video it is >= 0.79),
#: or is shorter than this fraction of that line.
MIN_PALM_SINE = 0.2
#: A frame's thumb within this many hand sizes (wrist to middle MCP) of the palm plane gives no
#: side.
SIDE_MARGIN = 0.05
#: Majority of the decided frames a recording's side needs.
_SIDE_MAJORITY = 2.0 / 3.0
_THUMB_BASE = [1, 2]


def palm_rotation(points: np.ndarray) -> np.ndarray | None:
    """The keypoint frame of 21 landmarks (21, 3) in any frame: a rotation whose rows are its
    axes in the points' coordinates, or None when the palm spans no plane (see the module
    docstring) or a palm point is not finite."""
    pts = np.asarray(points, dtype=float)
    palm = pts[[0, 5, 9, 17]]
    if not np.isfinite(palm).all():
        return None
    z = pts[9] - pts[0]
    y = pts[5] - pts[17]
    z_len = float(np.linalg.norm(z))
    y_len = float(np.linalg.norm(y))
    if not z_len > 0.0 or y_len < MIN_PALM_SINE * z_len:
        return None
    if float(np.linalg.norm(np.cross(z, y))) < MIN_PALM_SINE * z_len * y_len:
        return None
    return keypoint_frame(pts)


def align(points: np.ndarray, left: bool = False) -> tuple[np.ndarray, np.ndarray] | None:
    """Landmarks (21, 3) [m] in the keypoint frame (origin at the wrist), a left hand mirrored
    into a right one, and the frame's rotation (rows: its axes in the points' coordinates, before
    the mirroring); None when a point is not finite or the palm gives no frame
    (:func:`palm_rotation`)."""
    pts = np.asarray(points, dtype=float)
    R = palm_rotation(pts)
    if R is None or not np.isfinite(pts).all():
        return None
    keypoints = (pts - pts[0]) @ R.T
    return (mirror_left(keypoints) if left else keypoints), R


def to_wrist_frame(points: np.ndarray, left: bool = False) -> np.ndarray | None:
    """Landmarks (21, 3) [m] in the keypoint frame, a left hand mirrored into a right one; None
    when the palm gives no frame (:func:`align`)."""
    aligned = align(points, left)
    return None if aligned is None else aligned[0]


def thumb_side(keypoints: np.ndarray) -> np.ndarray:
    """Where the thumb's base is, for keypoints (..., 21, 3) in the keypoint frame: its mean x
    over the CMC and MCP in hand sizes (wrist to middle MCP); > 0 on a right hand's palm side,
    < 0 on a left hand's. NaN where a point is missing."""
    arr = np.asarray(keypoints, dtype=float)
    size = np.linalg.norm(arr[..., 9, :] - arr[..., 0, :], axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (arr[..., _THUMB_BASE, 0].mean(axis=-1) - arr[..., 0, 0]) / size


def hand_side(keypoints: np.ndarray) -> str:
    """The side of the hand that keypoints in the keypoint frame look like: ``"right"``,
    ``"left"`` or ``""`` (undecided), for one frame (21, 3) or a recording (T, 21, 3) (the side of
    two thirds of the frames that decide, NaN frames skipped)."""
    side = np.atleast_1d(thumb_side(keypoints))
    side = side[np.isfinite(side)]
    right = int((side > SIDE_MARGIN).sum())
    left = int((side < -SIDE_MARGIN).sum())
    decided = right + left
    if decided == 0:
        return ""
    if right >= _SIDE_MAJORITY * decided:
        return "right"
    if left >= _SIDE_MAJORITY * decided:
        return "left"
    return ""


def warn_if_left(keypoints: np.ndarray, rotation: np.ndarray | None) -> None:
    """Warn when a recording (T, 21, 3) given as a right hand looks like a left one (the thumb's
    side of the palm), as a mirrored recording does; ``rotation`` turns it into the keypoint
    frame first."""
    rotated = keypoints if rotation is None else keypoints @ rotation.T
    if hand_side(rotated) == "left":
        warnings.warn(
            "the keypoints look like a left hand (the thumb on the other side of the palm); "
            "if they are, say so (left=True, --left), else check their frame",
            SynergyKinWarning,
            stacklevel=4,
        )
