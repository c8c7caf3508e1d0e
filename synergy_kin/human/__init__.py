"""Inputs from a real human hand: tracked keypoints and glove joint angles, the paradigmatic
hand fitted to keypoints, position-level object tracking, and the Retargeter."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.human.landmarks import (
        KEYPOINT_FRAME,
        LANDMARKS,
        TIPS,
        keypoint_frame,
    )
    from synergy_kin.human.recording import (
        Recording,
        read_joint_angles,
        read_keypoints,
    )
    from synergy_kin.human.retargeter import (
        Retargeter,
    )
    from synergy_kin.human.routes import (
        ROUTES,
    )
    from synergy_kin.human.synthetic import (
        MOTIONS,
        synthetic_recording,
    )
    from synergy_kin.human.tracking import (
        ObjectTracker,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "KEYPOINT_FRAME": "synergy_kin.human.landmarks",
        "LANDMARKS": "synergy_kin.human.landmarks",
        "TIPS": "synergy_kin.human.landmarks",
        "keypoint_frame": "synergy_kin.human.landmarks",
        "Recording": "synergy_kin.human.recording",
        "read_joint_angles": "synergy_kin.human.recording",
        "read_keypoints": "synergy_kin.human.recording",
        "ROUTES": "synergy_kin.human.routes",
        "Retargeter": "synergy_kin.human.retargeter",
        "MOTIONS": "synergy_kin.human.synthetic",
        "synthetic_recording": "synergy_kin.human.synthetic",
        "ObjectTracker": "synergy_kin.human.tracking",
    },
)

__all__ = [
    "KEYPOINT_FRAME",
    "LANDMARKS",
    "MOTIONS",
    "ROUTES",
    "TIPS",
    "ObjectTracker",
    "Recording",
    "Retargeter",
    "keypoint_frame",
    "read_joint_angles",
    "read_keypoints",
    "synthetic_recording",
]
