"""The 21 hand landmarks of hand trackers (MediaPipe / MANO order), their frame, and where they
sit on the paradigmatic hand.

Landmark order: 0 wrist; 1-4 thumb CMC, MCP, IP, tip; 5-8 index MCP, PIP, DIP, tip; 9-12
middle; 13-16 ring; 17-20 little. Keypoints come in the frame hand-tracking retargeting tools
produce after their wrist alignment (:data:`KEYPOINT_FRAME`): origin at the wrist, z from the
wrist to the middle finger's MCP, y toward the index side in the palm plane, x = y × z (out of
the palm of a right hand: the fingers flex toward +x). A left hand in that frame is the mirror
image of a right one; :func:`mirror_left` turns it into a right hand (x -> -x).

The paradigmatic hand carries each landmark at a joint origin or fingertip
(:data:`PARADIGMATIC_FRAMES`); :func:`keypoint_frame` builds the keypoint frame of any set of 21
landmarks the way the trackers do, so that keypoints are expressed in a hand model's base frame
by the model's own landmarks (:func:`keypoints_to_model`).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "LANDMARKS",
    "N_LANDMARKS",
    "TIPS",
    "THUMB_TIP",
    "INDEX_TIP",
    "BONES",
    "PARADIGMATIC_FRAMES",
    "KEYPOINT_FRAME",
    "keypoint_frame",
    "mirror_left",
]

LANDMARKS: tuple[str, ...] = (
    "wrist",
    "thumb_cmc", "thumb_mcp", "thumb_ip", "thumb_tip",
    "index_mcp", "index_pip", "index_dip", "index_tip",
    "middle_mcp", "middle_pip", "middle_dip", "middle_tip",
    "ring_mcp", "ring_pip", "ring_dip", "ring_tip",
    "little_mcp", "little_pip", "little_dip", "little_tip",
)  # fmt: skip
N_LANDMARKS = len(LANDMARKS)
#: The five fingertips, thumb first.
TIPS: tuple[int, ...] = (4, 8, 12, 16, 20)
THUMB_TIP, INDEX_TIP = 4, 8
#: The bones (landmark pairs) of the hand skeleton: each finger's chain from the wrist.
BONES: tuple[tuple[int, int], ...] = tuple(
    (0 if k == 0 else base + k - 1, base + k) for base in (1, 5, 9, 13, 17) for k in range(4)
) + ((5, 9), (9, 13), (13, 17))

#: The paradigmatic hand's frame at each landmark (joint origins; its palm origin is the wrist).
PARADIGMATIC_FRAMES: tuple[str, ...] = (
    "palm",
    "thumb_link1", "thumb_link3", "thumb_link4", "thumb_tip",
    "index_link1", "index_link3", "index_link4", "index_tip",
    "middle_link1", "middle_link3", "middle_link4", "middle_tip",
    "ring_link1", "ring_link3", "ring_link4", "ring_tip",
    "little_link1", "little_link3", "little_link4", "little_tip",
)  # fmt: skip

KEYPOINT_FRAME = (
    "origin at the wrist; z from the wrist to the middle finger's MCP; y toward the index side "
    "in the palm plane; x = y x z (out of the palm of a right hand)"
)


def keypoint_frame(points: np.ndarray) -> np.ndarray:
    """The keypoint frame of 21 landmarks (21, 3): a rotation whose rows are its x, y, z axes in
    the points' coordinates (:data:`KEYPOINT_FRAME`; y from the little finger's MCP toward the
    index finger's, made orthogonal to z)."""
    z = points[9] - points[0]
    z = z / np.linalg.norm(z)
    y = points[5] - points[17]
    y = y - (y @ z) * z
    y = y / np.linalg.norm(y)
    return np.vstack([np.cross(y, z), y, z])


def mirror_left(keypoints: np.ndarray) -> np.ndarray:
    """A left hand's keypoints (..., 21, 3) in the keypoint frame as a right hand's: the mirror
    image through the palm plane (x -> -x), so that the fingers flex toward +x."""
    out = np.array(keypoints, dtype=float, copy=True)
    out[..., 0] *= -1.0
    return out
