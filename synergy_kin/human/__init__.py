"""Inputs from a real human hand: tracked keypoints and glove joint angles, the paradigmatic
hand fitted to keypoints, position-level object tracking, and the Retargeter."""

from synergy_kin.human.landmarks import KEYPOINT_FRAME, LANDMARKS, TIPS, keypoint_frame
from synergy_kin.human.recording import Recording, read_joint_angles, read_keypoints
from synergy_kin.human.retargeter import ROUTES, Retargeter
from synergy_kin.human.synthetic import MOTIONS, synthetic_recording
from synergy_kin.human.tracking import ObjectTracker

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
