"""When the two virtual objects are made to coincide: the calibrations of a retargeting.

- :class:`ReferenceCalibration` (``"reference"``, the default): the human hand at the synergies'
  mean posture (scaled to the person), the robot's posture fitted to it (the paper's pair of
  reference postures);
- :class:`FirstFrameCalibration` (``"first"``): the first frame, the robot fitted to it;
- :class:`OpenCalibration` (``"open"``): both hands open (every joint at 0 inside its limits);
- :class:`FrameCalibration`: a given frame, keypoints (21, 3) or joint angles;
- :class:`FrameNumberCalibration`: frame N of the recording a run is given.

:func:`calibration_from` is the one parser, from what the command line and
:class:`~synergy_kin.human.config.RetargetConfig` give (a name, a frame number) or a frame. The
human points come from the route (:class:`~synergy_kin.human.routes.route.Route`), which knows
how its points are made; the robot's posture at the calibration is fitted to them by the
Retargeter (:func:`synergy_kin.human.calibration.fit_posture`) unless the calibration says not.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.human.landmarks import N_LANDMARKS
from synergy_kin.human.recording import check_angles, check_keypoints

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand
    from synergy_kin.human.routes.route import Route

__all__ = [
    "CALIBRATIONS",
    "Calibration",
    "ReferenceCalibration",
    "FirstFrameCalibration",
    "OpenCalibration",
    "FrameCalibration",
    "FrameNumberCalibration",
    "calibration_from",
    "calibration_setting",
]


class Calibration(ABC):
    """When the objects are made to coincide, and the human points then.

    Attributes
    ----------
    name
        What the run's record calls it.
    fits_robot
        Whether the robot's posture at the calibration is fitted to the human's points (else it
        is :meth:`robot_start`).
    """

    name: ClassVar[str] = "calibration"
    fits_robot: ClassVar[bool] = True

    def robot_start(self, robot: Hand) -> np.ndarray:
        """The robot's configuration at the calibration unless fitted [rad]."""
        return robot.start

    @abstractmethod
    def human_points(self, route: Route, points: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """The human points (n, 3) [m, common frame] at the calibration, which happens at the
        frame ``frame`` whose human points are ``points``."""

    def for_recording(self, frames: np.ndarray) -> Calibration:
        """This calibration for a run of ``frames`` (a frame number becomes its frame)."""
        return self

    def check(self, route: str, inputs: tuple[str, ...]) -> None:  # noqa: B027 (none refused)
        """Refuse a calibration the route ``route`` (taking ``inputs``) cannot make (default:
        none)."""

    @property
    def label(self) -> str:
        """The calibration as a run's record says it."""
        return self.name


class ReferenceCalibration(Calibration):
    """The human hand at the synergies' mean posture, the robot's posture fitted to it."""

    name = "reference"

    def human_points(self, route: Route, points: np.ndarray, frame: np.ndarray) -> np.ndarray:
        return route.posture_points(route.human.mean, frame)


class FirstFrameCalibration(Calibration):
    """The first frame whose points are seen, the robot's posture fitted to it."""

    name = "first"

    def human_points(self, route: Route, points: np.ndarray, frame: np.ndarray) -> np.ndarray:
        return points


class OpenCalibration(Calibration):
    """Both hands open: every joint at the value in its range nearest 0."""

    name = "open"
    fits_robot = False

    def robot_start(self, robot: Hand) -> np.ndarray:
        return open_configuration(robot.lower, robot.upper)

    def human_points(self, route: Route, points: np.ndarray, frame: np.ndarray) -> np.ndarray:
        hand = route.human.hand
        return route.posture_points(open_configuration(hand.lower, hand.upper), frame)


class FrameCalibration(Calibration):
    """A given frame: keypoints (21, 3) [m] or the paradigmatic hand's joint angles [rad].

    Parameters
    ----------
    frame
        The frame (checked here).
    n_joints
        The paradigmatic hand's joints (the length of an angle frame).
    """

    name = "given frame"

    def __init__(self, frame: np.ndarray, n_joints: int) -> None:
        arr = np.asarray(frame, dtype=float)
        if arr.shape == (N_LANDMARKS, 3):
            self.kind, self.frame = "keypoints", check_keypoints(arr[None])[0]
        elif arr.shape == (n_joints,):
            self.kind, self.frame = "angles", check_angles(arr[None], n_joints)[0]
        else:
            raise MappingError(
                f"a calibration frame has shape {arr.shape}; give keypoints (21, 3) [m] or "
                f"{n_joints} joint angles [rad]"
            )

    def check(self, route: str, inputs: tuple[str, ...]) -> None:
        if self.kind not in inputs:
            raise MappingError(f"the {route} route calibrates on keypoints (21, 3), not angles")

    def human_points(self, route: Route, points: np.ndarray, frame: np.ndarray) -> np.ndarray:
        if self.kind == "keypoints":
            return route.keypoint_frame_points(self.frame)
        return route.angle_frame_points(self.frame)


class FrameNumberCalibration(Calibration):
    """Frame ``number`` (0-based) of the recording a run is given."""

    def __init__(self, number: int, n_joints: int) -> None:
        self.number, self.n_joints = int(number), n_joints

    @property
    def label(self) -> str:
        return f"frame {self.number}"

    def human_points(self, route: Route, points: np.ndarray, frame: np.ndarray) -> np.ndarray:
        raise MappingError(
            "a calibration by frame number needs the recording: give it to run(), or give the "
            "frame itself as the calibration"
        )

    def for_recording(self, frames: np.ndarray) -> Calibration:
        n = self.number
        if not 0 <= n < len(frames) or not np.isfinite(frames[n]).all():
            raise MappingError(
                f"calibration frame {n} is not a whole frame of the recording "
                f"(0..{len(frames) - 1}, no NaN); choose another"
            )
        return FrameCalibration(frames[n], self.n_joints)


_NAMED: dict[str, type[Calibration]] = {
    c.name: c for c in (ReferenceCalibration, FirstFrameCalibration, OpenCalibration)
}
#: The named calibrations (a frame or a frame number can be given instead).
CALIBRATIONS: tuple[str, ...] = tuple(_NAMED)


def _is_frame_number(value: Any) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def calibration_setting(value: Any) -> str | int | None:
    """A calibration given as a name or a frame number, as a setting holds it (None for a frame
    or a :class:`Calibration`, which no setting holds)."""
    if isinstance(value, str):
        return value
    return int(value) if _is_frame_number(value) else None


def calibration_from(value: Any, n_joints: int) -> Calibration:
    """The calibration ``value`` names: ``"reference"``, ``"first"``, ``"open"``, a frame number
    (an int >= 0) of a run's recording, a frame (keypoints (21, 3) [m] or ``n_joints`` joint
    angles [rad]), or a :class:`Calibration`."""
    if isinstance(value, Calibration):
        return value
    if isinstance(value, str):
        if value not in _NAMED:
            raise MappingError(
                f"unknown calibration {value!r}; choose one of {', '.join(CALIBRATIONS)} or give "
                "a frame"
            )
        return _NAMED[value]()
    if _is_frame_number(value):
        if value < 0:
            raise MappingError(f"calibration frame {value} is negative; give a frame 0, 1, ...")
        return FrameNumberCalibration(int(value), n_joints)
    return FrameCalibration(value, n_joints)
