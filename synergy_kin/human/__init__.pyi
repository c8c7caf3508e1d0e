# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .alignment import hand_side as hand_side
from .config import RetargetConfig as RetargetConfig
from .detection import HandDetector as HandDetector
from .frames import Frame as Frame
from .landmarks import KEYPOINT_FRAME as KEYPOINT_FRAME
from .landmarks import LANDMARKS as LANDMARKS
from .landmarks import TIPS as TIPS
from .landmarks import keypoint_frame as keypoint_frame
from .postures import FittedPostures as FittedPostures
from .postures import postures_from_keypoints as postures_from_keypoints
from .recording import Recording as Recording
from .recording import read_joint_angles as read_joint_angles
from .recording import read_keypoint_frames as read_keypoint_frames
from .recording import read_keypoints as read_keypoints
from .retargeter import Retargeter as Retargeter
from .routes.registry import ROUTES as ROUTES
from .routes.registry import route_names as route_names
from .smoothing import Smoothing as Smoothing
from .sources.tracked import TrackedRecording as TrackedRecording
from .synthetic import MOTIONS as MOTIONS
from .synthetic import synthetic_recording as synthetic_recording
from .tracking import ObjectTracker as ObjectTracker
