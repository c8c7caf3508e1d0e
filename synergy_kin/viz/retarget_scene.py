"""The scene of a retargeting run, loaded into a meshcat viewer: the tracked human hand's 21
keypoints as a skeleton beside the robot hand it drives, both virtual objects, and the animation.

The human side has no hand model: its landmarks (small spheres) and bones
(:data:`synergy_kin.human.landmarks.BONES`, thin cylinders) are drawn from the recorded keypoints
themselves. It is turned into the orientation the paradigmatic hand has in
:func:`~synergy_kin.viz.build_scene` (the keypoint frame relates to the common hand frame through
the paradigmatic hand's own keypoint frame, :class:`synergy_kin.human.hand_fit.HandFit`), so that
the skeleton and the robot hand, turned by its ``hand_frame``, appear alike: fingers up, palms
towards the default camera, the robot ``spacing`` metres to the right (+x). The robot is drawn as
:func:`~synergy_kin.viz.build_scene` draws it (its meshes, or sticks from its kinematics).

A frame whose landmarks hold a NaN is a lost one (the tracker lost the hand): it shows the last
tracked frame (before the first tracked frame, the first one). The human object is held the same
way, on its own frames.

Scene tree (meshcat paths)::

    /meshcat/synergy_kin                          the whole scene, centred on the origin
    /meshcat/synergy_kin/human                    the keypoint frame, placed in the scene
    /meshcat/synergy_kin/human/landmarks/<name>   landmarks (LANDMARKS names: wrist, thumb_cmc..)
    /meshcat/synergy_kin/human/bones/<a>-<b>      bones between landmarks a and b
    /meshcat/synergy_kin/human/object             the human virtual object (a unit sphere, scaled)
    /meshcat/synergy_kin/human/path               its centre's path
    /meshcat/synergy_kin/robot/...                the robot, as in build_scene

Positions are in metres.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np
from meshcat.animation import Animation

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.human.landmarks import BONES, LANDMARKS
from synergy_kin.io import prepare_output_file
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._checks import _check_retarget, _finite_frames
from synergy_kin.viz._transforms import _transform, _translation
from synergy_kin.viz.camera import _view
from synergy_kin.viz.hand_drawing import _HandDrawing
from synergy_kin.viz.html_export import HTML_VIEW, _write_page
from synergy_kin.viz.scene import (
    _DISPLAY,
    SceneInfo,
    _animate_hand,
    _animate_object,
    _auto_spacing,
    _check_options,
    _clip_frames,
    _hand_extent,
    _layout_samples,
    _load_object,
    _load_path,
    _load_side,
    _object_tips,
    _placed,
    _play_and_aim,
    _pose_geometry,
    frame_indices,
)
from synergy_kin.viz.style import (
    _POINT_COLOR,
    HUMAN_COLOR,
    ROBOT_COLOR,
    SCENE_ROOT,
    _color,
    _rgb_int,
)

__all__ = ["RetargetSceneInfo", "build_retarget_scene", "export_retarget_html"]

_HUMAN = f"{SCENE_ROOT}/human"
_BONE_RADIUS = 0.5  # of the landmark radius: the joints stand out of the bones


@dataclass(frozen=True)
class RetargetSceneInfo(SceneInfo):
    """What :func:`build_retarget_scene` put into the viewer: as :class:`SceneInfo`, but
    ``placements["human"]`` is the keypoint frame's transform in the scene root's frame.

    Attributes
    ----------
    held
        (T,) bool: the samples whose landmarks were lost (NaN) and show another frame's.
    """

    held: np.ndarray = field(repr=False)


@functools.cache
def _keypoint_to_common() -> np.ndarray:
    """Rotation from the keypoint frame to the common hand frame
    (:attr:`synergy_kin.human.hand_fit.HandFit.keypoint_to_common`)."""
    # imported here: HandFit loads the paradigmatic hand, which only a drawing needs
    from synergy_kin.human.hand_fit import HandFit

    R = HandFit().keypoint_to_common.copy()
    R.setflags(write=False)  # cached: shared by every call
    return R


def _hold_last_finite(*arrays: np.ndarray) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
    """``arrays`` (T, ...) with each lost frame (a NaN in any of them) replaced by the last
    finite frame before it, or by the first finite frame where none comes before; and the (T,)
    mask of the lost frames.

    Raises
    ------
    ConfigurationError
        No frame is finite.
    """
    finite = _finite_frames(*arrays)
    if not finite.any():
        raise ConfigurationError("no frame is finite; there is nothing to hold")
    n = finite.size
    last = np.maximum.accumulate(np.where(finite, np.arange(n), -1))
    source = np.where(last >= 0, last, int(np.argmax(finite)))
    return tuple(np.asarray(a, dtype=float)[source] for a in arrays), ~finite


def _y_to(u: np.ndarray) -> np.ndarray:
    """The shortest rotation taking +y to the unit vector ``u`` (meshcat's cylinders lie
    along y)."""
    c = float(u[1])
    if c < -1.0 + 1e-9:  # antiparallel: any half-turn about an axis normal to y
        return np.diag([1.0, -1.0, -1.0])
    v = np.array([u[2], 0.0, -u[0]])  # y x u
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return np.eye(3) + K + K @ K / (1.0 + c)


def _bone(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Rotation, midpoint [m] and length [m] of the unit cylinder drawn from ``a`` to ``b``."""
    d = b - a
    length = float(np.linalg.norm(d))
    R = _y_to(d / length) if length > 1e-9 else np.eye(3)
    # a zero scale makes the node's matrix singular in three.js
    return R, 0.5 * (a + b), max(length, 1e-6)


def _human_extent(
    landmarks: np.ndarray, center: np.ndarray, axes: np.ndarray, semi: np.ndarray
) -> np.ndarray:
    """Points (k x 3) in the keypoint frame that bound the skeleton and its object [m] over the
    frames given (the first axis of every array)."""
    tips = [_object_tips(c, a, s) for c, a, s in zip(center, axes, semi, strict=True)]
    return np.vstack([landmarks.reshape(-1, 3), *tips])


def build_retarget_scene(
    vis: meshcat.Visualizer,
    traj: Trajectory,
    robot: Hand,
    *,
    spacing: float | None = None,
    max_frames: int = 200,
    speed: float = 1.0,
    loop: bool = True,
    play: bool = True,
    robot_color: Sequence[float] | None = ROBOT_COLOR,
    point_radius: float = 0.003,
    camera: bool = True,
) -> RetargetSceneInfo:
    """Load a retargeting run into a meshcat viewer: the human keypoints as a skeleton, the robot
    hand, both objects, and the animation of the motion.

    Parameters
    ----------
    vis
        The viewer (``meshcat.Visualizer``, root path ``/meshcat``). Nodes under
        ``/meshcat/synergy_kin`` are replaced.
    traj
        The run, T samples: ``t`` (T,) [s]; the robot's ``q_r`` (T, nq) [rad], ``p_r`` (T, n, 3)
        and object ``center_r``, ``axes_r``, ``semi_axes_r`` in its base frame [m], all finite;
        the human ``landmarks`` (T, 21, 3) and object ``center_h``, ``axes_h``, ``semi_axes_h``
        in the keypoint frame [m], where a frame with a NaN is lost and shows the last tracked
        one.
    robot
        The robot hand the run drove (its joint and point counts must match ``traj``).
    spacing
        Distance between the two virtual objects' start centres along x [m]; the robot is on the
        +x side. Default: both sides' widths over the motion plus 4 cm, so that they never
        overlap.
    max_frames
        At most this many animation frames, spread evenly over the samples (>= 2).
    speed
        Playback speed; 1 plays in the run's time.
    loop
        Repeat the animation (otherwise it plays once and returns to the start).
    play
        Start playing when the scene loads.
    robot_color
        RGB in [0, 1] of the robot's geometry, lighter or darker per link as its URDF colour
        is; ``None`` keeps the URDF colours. The skeleton is drawn in
        :data:`~synergy_kin.viz.HUMAN_COLOR`.
    point_radius
        Radius of the landmark and reference-point spheres [m]; the bones are half as thick.
    camera
        Aim meshcat's default camera at the scene, as :func:`~synergy_kin.viz.build_scene`.

    Returns
    -------
    RetargetSceneInfo
        As :class:`~synergy_kin.viz.SceneInfo` (``placements["human"]`` places the keypoint
        frame), and ``held``: the samples whose landmarks were lost.

    Raises
    ------
    HandError
        The robot's meshes cannot be found or drawn.
    ConfigurationError
        The trajectory is no retargeting run of ``robot`` (an array missing or of the wrong
        shape, the robot's not finite, no tracked frame), or an option is out of range.
    """
    _check_retarget(traj, robot)
    _check_options(spacing, speed, point_radius)
    color = _color(robot_color, "robot_color")
    idx = frame_indices(len(traj), max_frames)
    (landmarks,), held = _hold_last_finite(traj.arrays["landmarks"])
    (c_h, a_h, s_h), _ = _hold_last_finite(
        traj.arrays["center_h"], traj.arrays["axes_h"], traj.arrays["semi_axes_h"]
    )
    q_r, c_r = traj.arrays["q_r"], traj.arrays["center_r"]

    vis[SCENE_ROOT].delete()
    drawing = _HandDrawing(vis, "robot", robot, color)

    # Both sides turned into the display orientation, each object's start centre at its origin,
    # as build_scene lays out two hands.
    rotations = {"human": _DISPLAY @ _keypoint_to_common(), "robot": _placed(robot.hand_frame)}
    samples = _layout_samples(idx)
    extents = {
        "human": (_human_extent(landmarks[samples], c_h[samples], a_h[samples], s_h[samples])
                  - c_h[0]) @ rotations["human"].T,
        "robot": (_hand_extent(drawing, traj, "r", q_r, samples) - c_r[0]) @ rotations["robot"].T,
    }  # fmt: skip
    if spacing is None:
        spacing = _auto_spacing(extents["human"], extents["robot"])
    offsets = {"human": np.zeros(3), "robot": np.array([spacing, 0.0, 0.0])}
    starts = {"human": c_h[0], "robot": c_r[0]}
    placements = {
        side: _transform(R, offsets[side] - R @ starts[side]) for side, R in rotations.items()
    }
    scene_pts = np.vstack([extents[side] + offsets[side] for side in rotations])
    center, eye = _view(scene_pts)
    vis[SCENE_ROOT].set_transform(_translation(-center))

    # The skeleton at the first sample.
    landmark_nodes = [f"{_HUMAN}/landmarks/{name}" for name in LANDMARKS]
    bone_nodes = [f"{_HUMAN}/bones/{LANDMARKS[a]}-{LANDMARKS[b]}" for a, b in BONES]
    object_node, path_node = f"{_HUMAN}/object", f"{_HUMAN}/path"
    vis[_HUMAN].set_transform(placements["human"])
    joint_mat = mg.MeshPhongMaterial(color=_rgb_int(_POINT_COLOR["human"]))
    for node, pos in zip(landmark_nodes, landmarks[0], strict=True):
        vis[node].set_object(mg.Sphere(point_radius), joint_mat)
        vis[node].set_transform(_translation(pos))
    bone_mat = mg.MeshPhongMaterial(color=_rgb_int(HUMAN_COLOR))
    bone_geom = mg.Cylinder(1.0, radius=_BONE_RADIUS * point_radius)
    for node, (a, b) in zip(bone_nodes, BONES, strict=True):
        R, mid, length = _bone(landmarks[0, a], landmarks[0, b])
        vis[node].set_object(bone_geom, bone_mat)
        vis[node].set_transform(_transform(R, mid, np.array([1.0, length, 1.0])))
    _load_object(vis, object_node, "human", c_h[0], a_h[0], s_h[0])
    _load_path(vis, path_node, "human", c_h)
    paths = [_HUMAN, *landmark_nodes, *bone_nodes, object_node, path_node]

    vis[drawing.root].set_transform(placements["robot"])
    paths += _pose_geometry(vis, drawing, q_r[0])
    paths += _load_side(vis, drawing, traj, "r", point_radius)

    # The animation: the skeleton's joints and bones (a bone's length as its scale along y, as
    # an object's semi-axes are its scale), the objects, the robot at the chosen samples.
    frames, fps = _clip_frames(traj.t, idx, speed)
    anim = Animation(default_framerate=fps)
    animated = [*landmark_nodes, *bone_nodes, object_node]
    animated += [*drawing.geom_nodes, *drawing.point_nodes, drawing.object_node]
    for frame, k in zip(frames, idx, strict=True):
        with anim.at_frame(vis, float(frame)) as fv:
            for node, pos in zip(landmark_nodes, landmarks[k], strict=True):
                fv[node].set_transform(_translation(pos))
            for node, (a, b) in zip(bone_nodes, BONES, strict=True):
                R, mid, length = _bone(landmarks[k, a], landmarks[k, b])
                fv[node].set_transform(_transform(R, mid))
                fv[node].set_property("scale", "vector3", [1.0, length, 1.0])
            _animate_object(fv, object_node, c_h[k], a_h[k], s_h[k])
            _animate_hand(fv, drawing, traj, "r", q_r[k], k)

    prefix = _play_and_aim(vis, anim, scene_pts, center, eye, play=play, loop=loop, camera=camera)
    return RetargetSceneInfo(
        paths=tuple(f"{prefix}/{p}" for p in [SCENE_ROOT, *paths]),
        animated=tuple(f"{prefix}/{p}" for p in animated),
        frame_indices=idx,
        fps=fps,
        duration=float(frames[-1] / fps),
        placements=placements,
        animation=anim,
        held=held,
    )


def _retarget_title(traj: Trajectory, robot: Hand) -> str:
    """The page title: the robot and the retargeting route."""
    route = traj.meta.get("route", "")
    return f"synergy_kin: human keypoints -> {robot.name}" + (f" ({route})" if route else "")


def export_retarget_html(
    traj: Trajectory,
    robot: Hand,
    path: str | Path,
    *,
    force: bool = False,
    **options: Any,
) -> Path:
    """Write the scene of a retargeting run and its animation as one self-contained HTML file.

    As :func:`~synergy_kin.viz.export_html`: the page embeds meshcat's viewer and the whole
    scene, needs no server and no network, and opens from ``file://``; it is assembled by a
    temporary meshcat server on 127.0.0.1 and written through a temporary sibling renamed onto
    ``path``, so a failure leaves no partial file. The inputs are checked before the server
    starts.

    Parameters
    ----------
    traj, robot
        As :func:`build_retarget_scene`.
    path
        The HTML file to write; missing parent directories are created. An existing file is
        replaced only when it is an earlier view (:data:`~synergy_kin.viz.html_export.HTML_VIEW`),
        or with ``force``.
    force
        Overwrite an existing file that is not an earlier view.
    **options
        Keyword arguments of :func:`build_retarget_scene` (``spacing``, ``max_frames``,
        ``speed``, ``loop``, ``play``, ``robot_color``, ``point_radius``, ``camera``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        ``path`` is a directory, a file that is not an earlier view (without ``force``), or its
        directory cannot be created or written.
    HandError, ConfigurationError
        As :func:`build_retarget_scene`.
    """
    path = prepare_output_file(path, HTML_VIEW, force=force)
    _check_retarget(traj, robot)  # before a server is started for nothing
    title = _retarget_title(traj, robot)
    return _write_page(path, title, force, build_retarget_scene, traj, robot, **options)
