"""Where meshcat's default camera goes so that the whole scene is in view, and the look of the
viewer around the scene (no axes, a small floor, a neutral background)."""

from __future__ import annotations

import meshcat
import numpy as np

__all__ = ["aim_camera", "camera_view"]

_CAMERA_DIRECTION = np.array([-0.3, -1.0, 0.5])  # from the scene centre towards the camera
_CAMERA_FOV = np.radians(75.0)  # meshcat's default perspective camera (vertical field of view)


def camera_view(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A camera target and eye offset (target -> eye) from which all ``points`` are in view.

    The camera looks along ``-_CAMERA_DIRECTION`` with meshcat's vertical field of view and a
    window aspect ratio of 1.5; the target is moved until the points' projection is centred.
    """
    back = _CAMERA_DIRECTION / np.linalg.norm(_CAMERA_DIRECTION)  # target -> camera
    forward = -back
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    tan_v = np.tan(0.5 * _CAMERA_FOV)
    tan_h = 1.5 * tan_v
    target = 0.5 * (points.min(axis=0) + points.max(axis=0))
    dist = 0.05
    for _ in range(4):
        rel = points - target
        ahead = rel @ forward  # depth of a point is dist + ahead
        x, y = rel @ right, rel @ up
        # The nearest distance with every point inside the view, with a 8 % margin.
        dist = 1.08 * float(
            max(np.max(np.abs(y) / tan_v - ahead), np.max(np.abs(x) / tan_h - ahead), 0.05)
        )
        depth = dist + ahead
        ax, ay = x / depth, y / depth  # tangents of the points' view angles
        target = target + dist * (
            0.5 * (ax.min() + ax.max()) * right + 0.5 * (ay.min() + ay.max()) * up
        )
    return target, dist * back


def aim_camera(vis: meshcat.Visualizer, eye: np.ndarray, floor_z: float) -> None:
    """Put meshcat's default camera at ``eye`` (it looks at the origin), and a floor at
    ``floor_z``; hide meshcat's axes and make the background neutral grey."""
    # meshcat's camera sits in a frame turned +90 deg about x (three.js is y-up): (x, z, -y).
    vis["/Cameras/default"].set_transform(np.eye(4))
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(eye[0]), float(eye[2]), float(-eye[1])]
    )
    vis["/Axes"].set_property("visible", False)
    # A neutral background (meshcat's default is a blue gradient, like the robot's colour).
    vis["/Background"].set_property("top_color", [0.98, 0.98, 0.98])
    vis["/Background"].set_property("bottom_color", [0.78, 0.79, 0.80])
    floor = np.diag([0.05, 0.05, 0.05, 1.0])  # the 20 m grid as a 1 m floor, 2.5 cm squares
    floor[2, 3] = floor_z
    vis["/Grid"].set_transform(floor)
