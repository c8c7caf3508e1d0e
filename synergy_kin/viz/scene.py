"""The scene of a mapping run, loaded into a meshcat viewer: both hands, their reference points,
virtual objects and centre paths, and the animation of the motion.

The scene shows the paradigmatic (human) hand and the robot hand side by side, each turned by its
``hand_frame`` so that both appear in the same anatomical orientation: fingers up, palms towards
the default camera, the robot ``spacing`` metres to the right of the human (+x). Each hand is drawn
with its own link geometry (:mod:`~synergy_kin.viz.hand_drawing`) in one colour family, with its
reference points as small spheres, its virtual object as a translucent ellipsoid (or sphere) that
moves and strains with the motion, and the path of the object's centre as a line. The motion plays
as a meshcat animation (play, pause, scrub and time scale in the viewer's "Animations" panel).

Scene tree (meshcat paths; ``<side>`` is ``human`` or ``robot``)::

    /meshcat/synergy_kin                        the whole scene, centred on the origin
    /meshcat/synergy_kin/<side>                 the hand's base frame, placed in the scene
    /meshcat/synergy_kin/<side>/visuals/<geom>  link geometry, one node per geometry object
    /meshcat/synergy_kin/<side>/points/<label>  reference points
    /meshcat/synergy_kin/<side>/object          the virtual object (a unit sphere, scaled)
    /meshcat/synergy_kin/<side>/path            the object centre's path

Positions are in metres, as everywhere in synergy_kin.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import meshcat
import numpy as np
from meshcat.animation import Animation, AnimationFrameVisualizer

from synergy_kin.hands import Hand
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._checks import check_trajectory
from synergy_kin.viz._transforms import (
    drawn_semi_axes,
    rotation_of,
    transform_matrix,
    translation_matrix,
)
from synergy_kin.viz.camera import aim_camera, camera_view
from synergy_kin.viz.hand_drawing import HandDrawing
from synergy_kin.viz.scene_parts import (
    auto_spacing,
    check_view_options,
    clip_frames,
    frame_indices,
    hand_extent,
    layout_samples,
    load_side,
    placed_rotation,
    pose_geometry,
)
from synergy_kin.viz.style import (
    HUMAN_COLOR,
    ROBOT_COLOR,
    SCENE_ROOT,
    checked_color,
)

__all__ = ["SceneInfo", "build_scene", "frame_indices"]

@dataclass(frozen=True)
class SceneInfo:
    """What :func:`build_scene` put into the viewer.

    Attributes
    ----------
    paths
        Every meshcat node created, as absolute paths (``/meshcat/synergy_kin/...``).
    animated
        The nodes the animation moves (a subset of ``paths``).
    frame_indices
        The trajectory samples used as animation frames (ascending, first and last included).
    fps
        Frame rate of the animation clip; frame ``k`` plays at ``t[frame_indices[k]] - t[0]``
        divided by ``speed``.
    duration
        Length of one playback [s].
    placements
        ``{"human": T, "robot": T}``: 4 x 4 transform of each hand's base frame in the scene
        root's frame [m].
    animation
        The meshcat animation that was sent.
    """

    paths: tuple[str, ...]
    animated: tuple[str, ...]
    frame_indices: np.ndarray
    fps: float
    duration: float
    placements: dict[str, np.ndarray]
    animation: Animation = field(repr=False)

    @property
    def n_frames(self) -> int:
        """Number of animation frames."""
        return int(self.frame_indices.size)


def _animate_object(
    fv: AnimationFrameVisualizer,
    node: str,
    center: np.ndarray,
    axes: np.ndarray,
    semi: np.ndarray,
) -> None:
    """One animation frame of an object: its pose, and its semi-axes as the node's scale (an
    animation's transform carries no scale)."""
    fv[node].set_transform(transform_matrix(rotation_of(axes), center))
    fv[node].set_property("scale", "vector3", drawn_semi_axes(semi).tolist())


def _animate_hand(
    fv: AnimationFrameVisualizer,
    drawing: HandDrawing,
    traj: Trajectory,
    suffix: str,
    q: np.ndarray,
    k: int,
) -> None:
    """One animation frame of a hand at sample ``k``: geometry at ``q``, points, object."""
    for node, M in zip(drawing.geom_nodes, drawing.geometry_placements(q), strict=True):
        fv[node].set_transform(transform_matrix(M.rotation, M.translation))
    for node, pos in zip(drawing.point_nodes, traj.arrays[f"p_{suffix}"][k], strict=True):
        fv[node].set_transform(translation_matrix(pos))
    _animate_object(
        fv,
        drawing.object_node,
        traj.arrays[f"center_{suffix}"][k],
        traj.arrays[f"axes_{suffix}"][k],
        traj.arrays[f"semi_axes_{suffix}"][k],
    )


def _play_and_aim(
    vis: meshcat.Visualizer,
    anim: Animation,
    scene_pts: np.ndarray,
    center: np.ndarray,
    eye: np.ndarray,
    *,
    play: bool,
    loop: bool,
    camera: bool,
) -> str:
    """Send the animation, aim the camera from ``eye`` at the scene (its points ``scene_pts``
    about their view ``center``, a floor just under them); returns the viewer's path prefix
    that makes node names absolute."""
    vis.set_animation(anim, play=play, repetitions=1_000_000 if loop else 1)
    if camera:
        aim_camera(vis, eye, float(scene_pts[:, 2].min() - center[2]) - 0.01)
    return str(vis.path.lower()).rstrip("/")


def build_scene(
    vis: meshcat.Visualizer,
    traj: Trajectory,
    human: Hand,
    robot: Hand,
    *,
    spacing: float | None = None,
    max_frames: int = 200,
    speed: float = 1.0,
    loop: bool = True,
    play: bool = True,
    human_color: Sequence[float] | None = HUMAN_COLOR,
    robot_color: Sequence[float] | None = ROBOT_COLOR,
    point_radius: float = 0.003,
    camera: bool = True,
) -> SceneInfo:
    """Load both hands, their objects and the animation of ``traj`` into a meshcat viewer.

    Parameters
    ----------
    vis
        The viewer (``meshcat.Visualizer``, root path ``/meshcat``). Nodes under
        ``/meshcat/synergy_kin`` are replaced.
    traj
        A mapping run of ``human`` onto ``robot`` (:meth:`synergy_kin.Mapper.run`).
    human, robot
        The hands the run was made with (their joint and point counts must match ``traj``).
    spacing
        Distance between the two virtual objects' start centres along x [m]; the robot is on the
        +x side. Default: the hands' widths over the motion plus 4 cm, so that they never
        overlap (about 0.25 m for the paradigmatic hand and Allegro).
    max_frames
        At most this many animation frames, spread evenly over the samples (>= 2).
    speed
        Playback speed; 1 plays in the run's time.
    loop
        Repeat the animation (otherwise it plays once and returns to the start).
    play
        Start playing when the scene loads.
    human_color, robot_color
        RGB in [0, 1] of each hand's geometry, lighter or darker per link as its URDF colour is;
        ``None`` keeps the URDF colours as they are.
    point_radius
        Radius of the reference-point spheres [m].
    camera
        Aim meshcat's default camera at the scene; also hide meshcat's axes, shrink its grid to a
        1 m floor under the hands and make the background a neutral grey.

    Returns
    -------
    SceneInfo

    Raises
    ------
    HandError
        A hand's meshes cannot be found (unresolvable ``package://`` URI, missing file) or drawn.
    ConfigurationError
        The trajectory does not fit the hands, or an option is out of range.
    """
    check_trajectory(traj, human, robot)
    check_view_options(spacing, speed, point_radius)
    colors = {
        "human": checked_color(human_color, "human_color"),
        "robot": checked_color(robot_color, "robot_color"),
    }
    idx = frame_indices(len(traj), max_frames)

    vis[SCENE_ROOT].delete()
    drawings = {
        "human": HandDrawing(vis, "human", human, colors["human"]),
        "robot": HandDrawing(vis, "robot", robot, colors["robot"]),
    }
    suffix = {"human": "h", "robot": "r"}
    q = {"human": traj.q_h, "robot": traj.q_r}

    # Each hand turned by hand_frame (then the display turn), its object's start centre at the
    # origin: its extent over a few frames of the motion (geometry boxes, points, object).
    rotations = {side: placed_rotation(d.hand.hand_frame) for side, d in drawings.items()}
    samples = layout_samples(idx)
    extents = {
        side: (
            hand_extent(d, traj, suffix[side], q[side], samples)
            - traj.arrays[f"center_{suffix[side]}"][0]
        )
        @ rotations[side].T
        for side, d in drawings.items()
    }
    if spacing is None:  # side by side with a gap, the robot to the right (+x)
        spacing = auto_spacing(extents["human"], extents["robot"])
    offsets = {"human": np.zeros(3), "robot": np.array([spacing, 0.0, 0.0])}
    placements = {
        side: transform_matrix(
            rotations[side],
            offsets[side] - rotations[side] @ traj.arrays[f"center_{suffix[side]}"][0],
        )
        for side in drawings
    }
    scene_pts = np.vstack([extents[side] + offsets[side] for side in drawings])
    center, eye = camera_view(scene_pts)

    paths: list[str] = []
    vis[SCENE_ROOT].set_transform(translation_matrix(-center))
    for side, d in drawings.items():
        vis[d.root].set_transform(placements[side])
        paths += pose_geometry(vis, d, q[side][0])
        paths += load_side(vis, d, traj, suffix[side], point_radius)

    # The animation: geometry placements, points and objects at the chosen samples.
    frames, fps = clip_frames(traj.t, idx, speed)
    anim = Animation(default_framerate=fps)
    animated: list[str] = []
    for d in drawings.values():
        animated += [*d.geom_nodes, *d.point_nodes, d.object_node]
    for frame, k in zip(frames, idx, strict=True):
        with anim.at_frame(vis, float(frame)) as fv:
            for side, d in drawings.items():
                _animate_hand(fv, d, traj, suffix[side], q[side][k], k)
    prefix = _play_and_aim(vis, anim, scene_pts, center, eye, play=play, loop=loop, camera=camera)
    return SceneInfo(
        paths=tuple(f"{prefix}/{p}" for p in [SCENE_ROOT, *paths]),
        animated=tuple(f"{prefix}/{p}" for p in animated),
        frame_indices=idx,
        fps=fps,
        duration=float(frames[-1] / fps),
        placements=placements,
        animation=anim,
    )
