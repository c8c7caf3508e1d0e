"""What the labels of a retargeting view say and where they stand, shared by the view of a
recording (:mod:`.retarget_scene`) and the live camera view (:mod:`.live_retarget`).

Each hand's label stands under it, each object's above the object (it moves with it), and
"hand lost" over the middle of the skeleton while the tracker has lost the hand. Positions are
in the scene root's frame [m] (z up, the camera on the -y side).
"""

from __future__ import annotations

import numpy as np

from synergy_kin.viz._transforms import drawn_semi_axes, rotation_of

__all__ = ["LABEL_GAP", "hand_labels", "label_spots", "object_label_heights"]

#: Between a label's centre and what it names [m].
LABEL_GAP = 0.015


def hand_labels(robot_name: str, route: str, k: int | None = None) -> dict[str, str]:
    """The labels' texts: ``human`` says which human hand the skeleton is (the tracked
    keypoints, or the paradigmatic hand rebuilt from ``k`` synergies in the synergies route),
    ``robot`` names the robot."""
    if route == "synergies":
        human = f"human: {k}-synergy fit" if k else "human: synergy fit"
    else:
        human = "human: tracked keypoints"
    return {
        "human": human,
        "robot": f"robot: {robot_name}",
        "human_object": "human object",
        "robot_object": "robot object",
        "lost": "hand lost",
    }


def label_spots(side_pts: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Where the still labels stand, from the points (k x 3) that bound each side in the scene:
    each hand's under its middle; "lost" over the middle of the human side."""
    spots = {}
    for side, pts in side_pts.items():
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        spots[side] = np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2] - LABEL_GAP])
    lo, hi = side_pts["human"].min(axis=0), side_pts["human"].max(axis=0)
    spots["lost"] = 0.5 * (lo + hi)
    return spots


def object_label_heights(
    placement: np.ndarray, center: np.ndarray, axes: np.ndarray, semi: np.ndarray
) -> np.ndarray:
    """Where an object's label stands at each frame (F, 3) [m]: above the top of the object of
    centres (F, 3), axes (F, 3, 3) and semi-axes (F, 3) in a side's frame placed by the 4 x 4
    ``placement``."""
    R = placement[:3, :3]
    c = center @ R.T + placement[:3, 3]
    # the ellipsoid's half-height along the scene's z: |row z of (R A diag(s))|
    rows = np.array(
        [(R @ rotation_of(a))[2] * drawn_semi_axes(s) for a, s in zip(axes, semi, strict=True)]
    )
    top = np.linalg.norm(rows, axis=1)
    return c + np.c_[np.zeros((len(c), 2)), top + LABEL_GAP]
