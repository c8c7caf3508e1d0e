"""Where the live camera view (:class:`~synergy_kin.viz.LiveRetargetView`) puts the two hands,
their labels and the camera, before any frame has come.

A recording's view lays its hands out over their motion (:mod:`.retarget_scene`); the live view
knows no motion ahead, so it bounds each side by postures it can foresee: the robot at its start
and open configurations, a hand the size of the paradigmatic one (15 % larger) open and closing,
each with its object. Both sides are turned into the common hand frame and the display
orientation, side by side (the robot a gap to the right), on one floor and at one depth.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from synergy_kin.hands import Hand
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.objects import fit_virtual_object
from synergy_kin.viz._transforms import transform_matrix
from synergy_kin.viz.camera import camera_view
from synergy_kin.viz.hand_drawing import HandDrawing
from synergy_kin.viz.retarget_labels import LABEL_GAP, label_spots
from synergy_kin.viz.scene_parts import DISPLAY, HAND_GAP, object_tips
from synergy_kin.viz.skeleton import keypoint_to_common

__all__ = ["LiveLayout", "live_layout", "model_landmarks"]


def model_landmarks(closing: float = 0.0) -> np.ndarray:
    """The paradigmatic hand's 21 landmarks in the keypoint frame [m], open, or each joint
    ``closing`` of the way to its upper limit."""
    from synergy_kin.human.hand_fit import HandFit

    fit = HandFit()
    q = fit.hand.clip(fit.q + closing * (fit.hand.upper - fit.q))
    return fit.hand.positions(q) @ fit.frame.T


def _robot_extent(drawing: HandDrawing, robot: Hand, method: str) -> np.ndarray:
    """Points (k x 3) in the robot's base frame that bound it and its object at its start and
    open configurations [m]."""
    pts = []
    for q in (robot.start, open_configuration(robot.lower, robot.upper)):
        p = robot.positions(q)
        obj = fit_virtual_object(method, p, None, check=False)
        pts += [drawing.corners(q), p, object_tips(obj.center, obj.axes, obj.semi_axes)]
    return np.vstack(pts)


def _human_extent(method: str, tracked: Sequence[int]) -> np.ndarray:
    """Points (k x 3) in the keypoint frame that bound a hand and its object: the paradigmatic
    hand's landmarks, open and closing, made 15 % larger (a person's hand may be) [m]."""
    pts = []
    for closing in (0.0, 0.6):
        landmarks = 1.15 * model_landmarks(closing)
        obj = fit_virtual_object(method, landmarks[list(tracked)], None, check=False)
        pts += [landmarks, object_tips(obj.center, obj.axes, obj.semi_axes)]
    return np.vstack(pts)


@dataclass(frozen=True)
class LiveLayout:
    """The live view's layout, in the scene root's frame [m].

    Attributes
    ----------
    placements
        ``{"human": T, "robot": T}``: 4 x 4 transforms of the keypoint frame and of the robot's
        base frame.
    spots
        Where the still labels stand (``human``, ``robot``, ``lost``, ``time``).
    center, eye
        The camera's target (the scene root is moved by ``-center``) and its offset from it.
    floor
        The floor's height below the target.
    """

    placements: dict[str, np.ndarray]
    spots: dict[str, np.ndarray]
    center: np.ndarray
    eye: np.ndarray
    floor: float


def live_layout(
    drawing: HandDrawing, robot: Hand, method: str, tracked: Sequence[int]
) -> LiveLayout:
    """Lay the live view out (see the module docstring)."""
    rotations = {"human": DISPLAY @ keypoint_to_common(), "robot": DISPLAY @ robot.hand_frame}
    local = {
        "human": _human_extent(method, tracked) @ rotations["human"].T,
        "robot": _robot_extent(drawing, robot, method) @ rotations["robot"].T,
    }
    lo = {side: pts.min(axis=0) for side, pts in local.items()}
    hi = {side: pts.max(axis=0) for side, pts in local.items()}
    mid_y = {side: 0.5 * (lo[side][1] + hi[side][1]) for side in local}
    offsets = {
        "human": np.zeros(3),
        "robot": np.array(
            [
                hi["human"][0] - lo["robot"][0] + HAND_GAP,
                mid_y["human"] - mid_y["robot"],
                lo["human"][2] - lo["robot"][2],
            ]
        ),
    }
    side_pts = {side: local[side] + offsets[side] for side in local}
    spots = label_spots(side_pts)
    every = np.vstack(list(side_pts.values()))
    spots["time"] = np.array([every[:, 0].min(), mid_y["human"], every[:, 2].max() + LABEL_GAP])
    scene_pts = np.vstack([every, *spots.values()])
    center, eye = camera_view(scene_pts)
    return LiveLayout(
        placements={side: transform_matrix(R, offsets[side]) for side, R in rotations.items()},
        spots=spots,
        center=center,
        eye=eye,
        floor=float(scene_pts[:, 2].min() - center[2]) - 0.01,
    )
