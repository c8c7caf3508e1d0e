"""The scene of a retargeting run, loaded into a meshcat viewer: the tracked human hand's 21
keypoints as a skeleton beside the robot hand it drives, both virtual objects, labels, and the
animation of every frame.

The human side has no hand model: its landmarks and bones (:mod:`.skeleton`) are drawn from the
run's ``landmarks``, the one human hand the robot followed: the input keypoints in the
``object`` route, the paradigmatic hand rebuilt from the synergies in the ``synergies`` route
(its label says which). Both sides stand in the common hand frame: the skeleton turned by
:attr:`HandFit().keypoint_to_common <synergy_kin.human.hand_fit.HandFit.keypoint_to_common>`,
the robot by its ``hand_frame``, then both by the display turn of
:func:`~synergy_kin.viz.build_scene` (common y, along the fingers, up; the back of the hand away
from the camera): fingers up, palms towards the default camera, the robot ``spacing`` metres to
the right (+x). The robot is drawn as :func:`~synergy_kin.viz.build_scene` draws it.

Every sample of the run is an animation frame, up to :data:`MAX_FRAMES` (10 minutes at 30 fps);
a longer run keeps that many, spread evenly, and its page says so. The tracks are typed arrays
(:mod:`.clips`): about 3 kB a frame for Allegro, so a 3-minute recording makes a page of about
20 MB.

A frame whose landmarks hold a NaN is a lost one (the tracker lost the hand): it shows the last
tracked frame (before the first tracked frame, the first one) and the label "hand lost" above
the skeleton. The human object is held the same way, on its own frames.

Scene tree (meshcat paths)::

    /meshcat/synergy_kin                          the whole scene, centred on the origin
    /meshcat/synergy_kin/human                    the keypoint frame, placed in the scene
    /meshcat/synergy_kin/human/landmarks/<name>   landmarks (LANDMARKS names: wrist, thumb_cmc..)
    /meshcat/synergy_kin/human/bones/<a>-<b>      bones between landmarks a and b
    /meshcat/synergy_kin/human/object             the human virtual object (a unit sphere, scaled)
    /meshcat/synergy_kin/human/path               its centre's path
    /meshcat/synergy_kin/robot/...                the robot, as in build_scene
    /meshcat/synergy_kin/labels/<name>            text labels (human, robot, human_object,
                                                  robot_object, lost), in the scene root's frame
    /meshcat/synergy_kin/clock                    no geometry: its x position is the number of
                                                  the animation frame shown (the page's clock)

Positions are in metres.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import meshcat
import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.io import prepare_output_file
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._checks import check_retarget, finite_frames
from synergy_kin.viz._transforms import (
    drawn_semi_axes,
    rotation_of,
    transform_matrix,
    translation_matrix,
)
from synergy_kin.viz.camera import aim_camera, camera_view
from synergy_kin.viz.clips import Clips
from synergy_kin.viz.hand_drawing import HandDrawing
from synergy_kin.viz.html_export import HTML_VIEW, write_page
from synergy_kin.viz.labels import TextSprite
from synergy_kin.viz.retarget_info import RetargetSceneInfo
from synergy_kin.viz.retarget_labels import (
    hand_labels,
    label_spots,
    object_label_heights,
)
from synergy_kin.viz.scene_parts import (
    DISPLAY,
    auto_spacing,
    check_view_options,
    clip_frames,
    frame_indices,
    hand_extent,
    layout_samples,
    load_object,
    load_path,
    load_side,
    object_tips,
    placed_rotation,
    pose_geometry,
)
from synergy_kin.viz.skeleton import Skeleton, bone_frames, keypoint_to_common
from synergy_kin.viz.style import ROBOT_COLOR, SCENE_ROOT, checked_color

__all__ = ["MAX_FRAMES", "build_retarget_scene", "export_retarget_html"]

#: The most animation frames a retargeting view keeps (10 minutes at 30 fps, a page of about
#: 55 MB for Allegro); a longer run keeps this many, spread evenly, and says so.
MAX_FRAMES = 18_000

_HUMAN = f"{SCENE_ROOT}/human"
_LABELS = f"{SCENE_ROOT}/labels"
_CLOCK = f"{SCENE_ROOT}/clock"


def _hold_last_finite(*arrays: np.ndarray) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
    """``arrays`` (T, ...) with each lost frame (a NaN in any of them) replaced by the last
    finite frame before it, or by the first finite frame where none comes before; and the (T,)
    mask of the lost frames.

    Raises
    ------
    ConfigurationError
        No frame is finite.
    """
    finite = finite_frames(*arrays)
    if not finite.any():
        raise ConfigurationError("no frame is finite; there is nothing to hold")
    n = finite.size
    last = np.maximum.accumulate(np.where(finite, np.arange(n), -1))
    source = np.where(last >= 0, last, int(np.argmax(finite)))
    return tuple(np.asarray(a, dtype=float)[source] for a in arrays), ~finite


def _samples(n: int, max_frames: int | None) -> np.ndarray:
    """The samples shown: all ``n`` up to ``max_frames`` (default :data:`MAX_FRAMES`)."""
    if max_frames is not None and (isinstance(max_frames, bool) or max_frames < 2):
        raise ConfigurationError(f"max_frames must be at least 2, got {max_frames!r}")
    return frame_indices(n, MAX_FRAMES if max_frames is None else int(max_frames))


def _human_extent(
    landmarks: np.ndarray, center: np.ndarray, axes: np.ndarray, semi: np.ndarray
) -> np.ndarray:
    """Points (k x 3) in the keypoint frame that bound the skeleton and its object [m] over the
    frames given (the first axis of every array)."""
    tips = [object_tips(c, a, s) for c, a, s in zip(center, axes, semi, strict=True)]
    return np.vstack([landmarks.reshape(-1, 3), *tips])


def _object_frames(axes: np.ndarray, semi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotations (F, 3, 3) and drawn semi-axes (F, 3) [m] of an object's frames."""
    return np.array([rotation_of(a) for a in axes]), np.array([drawn_semi_axes(s) for s in semi])


def _route_of(traj: Trajectory) -> tuple[str, int | None]:
    """The run's route and, for the synergies route, how many synergies rebuilt the hand."""
    route = str(traj.meta.get("route", "object"))
    z = traj.arrays.get("z")
    k = int(np.shape(z)[1]) if route == "synergies" and z is not None and np.ndim(z) == 2 else None
    return route, k


def build_retarget_scene(
    vis: meshcat.Visualizer,
    traj: Trajectory,
    robot: Hand,
    *,
    spacing: float | None = None,
    max_frames: int | None = None,
    speed: float = 1.0,
    loop: bool = True,
    play: bool = True,
    robot_color: Sequence[float] | None = ROBOT_COLOR,
    point_radius: float = 0.003,
    camera: bool = True,
) -> RetargetSceneInfo:
    """Load a retargeting run into a meshcat viewer: the human hand as a skeleton, the robot
    hand, both objects, their labels, and the animation of every frame.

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
        one. ``meta["route"]`` (and ``z`` for the synergies route) names the human hand drawn.
    robot
        The robot hand the run drove (its joint and point counts must match ``traj``).
    spacing
        Distance between the two virtual objects' start centres along x [m]; the robot is on the
        +x side. Default: both sides' widths over the motion plus 4 cm, so that they never
        overlap.
    max_frames
        At most this many animation frames, spread evenly over the samples (>= 2). Default
        (None): every sample, up to :data:`MAX_FRAMES`.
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

    Raises
    ------
    HandError
        The robot's meshes cannot be found or drawn.
    ConfigurationError
        The trajectory is no retargeting run of ``robot`` (an array missing or of the wrong
        shape, the robot's not finite, no tracked frame), or an option is out of range.
    """
    check_retarget(traj, robot)
    check_view_options(spacing, speed, point_radius)
    color = checked_color(robot_color, "robot_color")
    idx = _samples(len(traj), max_frames)
    (landmarks,), held = _hold_last_finite(traj.arrays["landmarks"])
    (c_h, a_h, s_h), _ = _hold_last_finite(
        traj.arrays["center_h"], traj.arrays["axes_h"], traj.arrays["semi_axes_h"]
    )
    q_r, p_r = traj.arrays["q_r"], traj.arrays["p_r"]
    c_r, a_r, s_r = (traj.arrays[k] for k in ("center_r", "axes_r", "semi_axes_r"))

    vis[SCENE_ROOT].delete()
    drawing = HandDrawing(vis, "robot", robot, color)

    # Both sides turned into the common frame and the display orientation, each object's start
    # centre at its side's origin, as build_scene lays out two hands.
    rotations = {
        "human": DISPLAY @ keypoint_to_common(),
        "robot": placed_rotation(robot.hand_frame),
    }
    samples = layout_samples(idx)
    extents = {
        "human": (_human_extent(landmarks[samples], c_h[samples], a_h[samples], s_h[samples])
                  - c_h[0]) @ rotations["human"].T,
        "robot": (hand_extent(drawing, traj, "r", q_r, samples) - c_r[0]) @ rotations["robot"].T,
    }  # fmt: skip
    if spacing is None:
        spacing = auto_spacing(extents["human"], extents["robot"])
    offsets = {"human": np.zeros(3), "robot": np.array([spacing, 0.0, 0.0])}
    starts = {"human": c_h[0], "robot": c_r[0]}
    placements = {
        side: transform_matrix(R, offsets[side] - R @ starts[side]) for side, R in rotations.items()
    }
    side_pts = {side: extents[side] + offsets[side] for side in rotations}
    route, k_syn = _route_of(traj)
    texts = hand_labels(robot.name, route, k_syn)
    spots = label_spots(side_pts)
    scene_pts = np.vstack([*side_pts.values(), *spots.values()])
    center, eye = camera_view(scene_pts)
    vis[SCENE_ROOT].set_transform(translation_matrix(-center))

    # The first sample: the skeleton, the human object and path, the robot and its side.
    skeleton = Skeleton(_HUMAN)
    object_node, path_node = f"{_HUMAN}/object", f"{_HUMAN}/path"
    vis[_HUMAN].set_transform(placements["human"])
    skeleton.load(vis, landmarks[0], point_radius)
    load_object(vis, object_node, "human", c_h[0], a_h[0], s_h[0])
    load_path(vis, path_node, "human", c_h)
    paths = [_HUMAN, *skeleton.nodes, object_node, path_node]
    vis[drawing.root].set_transform(placements["robot"])
    paths += pose_geometry(vis, drawing, q_r[0])
    paths += load_side(vis, drawing, traj, "r", point_radius)

    # Labels: each hand's under it, each object's above it (moving with it), "hand lost" above
    # the skeleton while the hand is lost.
    heights = {
        "human_object": object_label_heights(placements["human"], c_h[idx], a_h[idx], s_h[idx]),
        "robot_object": object_label_heights(placements["robot"], c_r[idx], a_r[idx], s_r[idx]),
    }
    label_nodes = {name: f"{_LABELS}/{name}" for name in texts}
    for name, text in texts.items():
        vis[label_nodes[name]].set_object(TextSprite(text))
        start = heights[name][0] if name in heights else spots[name]
        vis[label_nodes[name]].set_transform(translation_matrix(start))
    vis[label_nodes["lost"]].set_property("visible", bool(held[idx[0]]))
    paths += [*label_nodes.values(), _CLOCK]

    # The animation: every node that moves, at the chosen samples, as typed arrays; the clock
    # counts the frames.
    prefix = str(vis.path.lower()).rstrip("/")
    frames, fps = clip_frames(traj.t, idx, speed)
    clips = Clips(frames, fps, prefix)
    clips.vectors(_CLOCK, "position", np.c_[np.arange(idx.size), np.zeros((idx.size, 2))],
                  keep=True)  # fmt: skip
    lm = landmarks[idx]
    for i, node in enumerate(skeleton.landmark_nodes):
        clips.vectors(node, "position", lm[:, i])
    q_bone, mid, length = bone_frames(lm)
    for i, node in enumerate(skeleton.bone_nodes):
        clips.vectors(node, "position", mid[:, i])
        clips.rotations(node, q_bone[:, i])
        clips.vectors(node, "scale", np.c_[np.ones(idx.size), length[:, i], np.ones(idx.size)])
    for node, (c, a, s) in (
        (object_node, (c_h, a_h, s_h)),
        (drawing.object_node, (c_r, a_r, s_r)),
    ):
        R, semi = _object_frames(a[idx], s[idx])
        clips.poses(node, R, c[idx])
        clips.vectors(node, "scale", semi)
    placed = [drawing.geometry_placements(q) for q in q_r[idx]]
    for g, node in enumerate(drawing.geom_nodes):
        clips.poses(
            node,
            np.array([p[g].rotation for p in placed]),
            np.array([p[g].translation for p in placed]),
        )
    for i, node in enumerate(drawing.point_nodes):
        clips.vectors(node, "position", p_r[idx, i])
    for name, spot in heights.items():
        clips.vectors(label_nodes[name], "position", spot)
    clips.switch(label_nodes["lost"], "visible", held[idx])
    vis.window.send(clips.command(play=play, loop=loop))
    if camera:
        aim_camera(vis, eye, float(scene_pts[:, 2].min() - center[2]) - 0.01)

    return RetargetSceneInfo(
        paths=tuple(f"{prefix}/{p}" for p in [SCENE_ROOT, *paths]),
        animated=clips.paths,
        frame_indices=idx,
        n_samples=len(traj),
        fps=fps,
        duration=float(frames[-1] / fps),
        speed=float(speed),
        placements=placements,
        held=held,
        labels=dict(texts),
        clock=f"{prefix}/{_CLOCK}",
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

    The page also shows, over the scene (:mod:`.retarget_page`), the recording's time of the
    frame shown [s], its number, and "hand lost" while the tracker had lost the hand, as it
    plays and as it is scrubbed (meshcat's "Animations" panel); a legend of what is drawn; and,
    for a run longer than ``max_frames`` (default :data:`MAX_FRAMES`), how many frames it keeps.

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
    from synergy_kin.viz.retarget_page import overlay_html

    path = prepare_output_file(path, HTML_VIEW, force=force)
    check_retarget(traj, robot)  # before a server is started for nothing
    title = _retarget_title(traj, robot)

    def overlay(info: RetargetSceneInfo) -> str:
        return overlay_html(info, np.asarray(traj.t, dtype=float), robot.name)

    return write_page(
        path, title, force, build_retarget_scene, traj, robot, overlay=overlay, **options
    )
