"""Inputs from a real human hand: tracked keypoints and glove joint angles, a video or camera
tracked by MediaPipe (the ``video`` extra), the paradigmatic hand fitted to keypoints,
position-level object tracking, and the Retargeter."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.human.alignment import (
        hand_side,
    )
    from synergy_kin.human.config import (
        RetargetConfig,
    )
    from synergy_kin.human.detection import (
        HandDetector,
    )
    from synergy_kin.human.frames import (
        Frame,
    )
    from synergy_kin.human.landmarks import (
        KEYPOINT_FRAME,
        LANDMARKS,
        TIPS,
        keypoint_frame,
    )
    from synergy_kin.human.postures import (
        FittedPostures,
        postures_from_keypoints,
    )
    from synergy_kin.human.recording import (
        Recording,
        read_joint_angles,
        read_keypoint_frames,
        read_keypoints,
    )
    from synergy_kin.human.retargeter import (
        Retargeter,
    )
    from synergy_kin.human.routes import (
        ROUTES,
        route_names,
    )
    from synergy_kin.human.smoothing import (
        Smoothing,
    )
    from synergy_kin.human.sources.tracked import (
        TrackedRecording,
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
        "hand_side": "synergy_kin.human.alignment",
        "RetargetConfig": "synergy_kin.human.config",
        "HandDetector": "synergy_kin.human.detection",
        "Frame": "synergy_kin.human.frames",
        "KEYPOINT_FRAME": "synergy_kin.human.landmarks",
        "LANDMARKS": "synergy_kin.human.landmarks",
        "TIPS": "synergy_kin.human.landmarks",
        "keypoint_frame": "synergy_kin.human.landmarks",
        "Recording": "synergy_kin.human.recording",
        "read_joint_angles": "synergy_kin.human.recording",
        "read_keypoints": "synergy_kin.human.recording",
        "read_keypoint_frames": "synergy_kin.human.recording",
        "FittedPostures": "synergy_kin.human.postures",
        "postures_from_keypoints": "synergy_kin.human.postures",
        "ROUTES": "synergy_kin.human.routes",
        "route_names": "synergy_kin.human.routes",
        "Smoothing": "synergy_kin.human.smoothing",
        "TrackedRecording": "synergy_kin.human.sources.tracked",
        "Retargeter": "synergy_kin.human.retargeter",
        "MOTIONS": "synergy_kin.human.synthetic",
        "synthetic_recording": "synergy_kin.human.synthetic",
        "ObjectTracker": "synergy_kin.human.tracking",
    },
)

__all__ = [
    "Frame",
    "HandDetector",
    "KEYPOINT_FRAME",
    "LANDMARKS",
    "MOTIONS",
    "ROUTES",
    "TIPS",
    "ObjectTracker",
    "Recording",
    "RetargetConfig",
    "Retargeter",
    "Smoothing",
    "TrackedRecording",
    "hand_side",
    "keypoint_frame",
    "read_joint_angles",
    "read_keypoint_frames",
    "read_keypoints",
    "route_names",
    "FittedPostures",
    "postures_from_keypoints",
    "synthetic_recording",
]
