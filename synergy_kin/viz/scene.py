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
import meshcat.geometry as mg
import numpy as np
from meshcat.animation import Animation, AnimationFrameVisualizer

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._checks import _check_trajectory
from synergy_kin.viz._transforms import _rotation_of, _semi_axes, _transform, _translation
from synergy_kin.viz.camera import _aim_camera, _view
from synergy_kin.viz.hand_drawing import _HandDrawing
from synergy_kin.viz.style import (
    _OBJECT_COLOR,
    _OBJECT_OPACITY,
    _PATH_COLOR,
    _POINT_COLOR,
    HUMAN_COLOR,
    ROBOT_COLOR,
    SCENE_ROOT,
    _color,
    _rgb_int,
)

__all__ = ["SceneInfo", "build_scene", "frame_indices"]

# Common hand frame -> scene: common y (along the fingers) up, common z (back of the hand) away
# from the camera, common x (thumb -> little finger) towards -x. The camera looks along +y, so a
# right hand shows its palm with the thumb on the viewer's right, as one's own right hand held up.
_DISPLAY = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
_GAP = 0.04  # between the two hands when spacing is automatic [m]
_MAX_PATH_POINTS = 2000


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


def frame_indices(n_samples: int, max_frames: int = 200) -> np.ndarray:
    """Evenly spread sample indices for an animation of at most ``max_frames`` frames.

    Parameters
    ----------
    n_samples
        Number of samples of the trajectory (>= 1).
    max_frames
        Upper bound on the number of frames (>= 2).

    Returns
    -------
    ndarray of int
        Ascending unique indices in ``0 .. n_samples - 1``, the first and last included; all of
        them when ``n_samples <= max_frames``.
    """
    if n_samples < 1:
        raise ConfigurationError("the trajectory has no samples; run the mapping first")
    if max_frames < 2:
        raise ConfigurationError(f"max_frames must be at least 2, got {max_frames}")
    n = min(n_samples, max_frames)
    return np.unique(np.round(np.linspace(0, n_samples - 1, n)).astype(int))


def _placed(R_hand: np.ndarray) -> np.ndarray:
    """Rotation from a hand's base frame to the scene: hand_frame, then the display turn."""
    return _DISPLAY @ R_hand


def _object_transform(center: np.ndarray, axes: np.ndarray, semi: np.ndarray) -> np.ndarray:
    """The unit sphere's transform that makes it the object of ``center`` [m], principal
    ``axes`` (columns) and semi-axes ``semi`` [m]."""
    return _transform(_rotation_of(axes), center, _semi_axes(semi))


def _object_tips(center: np.ndarray, axes: np.ndarray, semi: np.ndarray) -> np.ndarray:
    """The 6 ends (6 x 3) of an object's drawn principal axes [m]: what bounds it."""
    tips = (_rotation_of(axes) * _semi_axes(semi)).T
    return np.vstack([center + tips, center - tips])


def _check_options(spacing: float | None, speed: float, point_radius: float) -> None:
    """Raise ConfigurationError for a layout or playback option out of range."""
    if spacing is not None and not (np.isfinite(spacing) and spacing >= 0):
        raise ConfigurationError(f"spacing must be a finite distance >= 0 [m], got {spacing!r}")
    if not (np.isfinite(speed) and speed > 0):
        raise ConfigurationError(f"speed must be a positive number, got {speed!r}")
    if not (np.isfinite(point_radius) and point_radius > 0):
        raise ConfigurationError(f"point_radius must be positive [m], got {point_radius!r}")


def _layout_samples(idx: np.ndarray) -> np.ndarray:
    """At most 12 of the animation's samples, spread evenly: enough to bound the motion without
    computing every frame's geometry twice."""
    return idx[np.unique(np.linspace(0, idx.size - 1, min(idx.size, 12)).astype(int))]


def _hand_extent(
    drawing: _HandDrawing, traj: Trajectory, suffix: str, q: np.ndarray, samples: np.ndarray
) -> np.ndarray:
    """Points (k x 3) in the hand's base frame that bound it over ``samples`` [m]: its
    geometry's boxes, its reference points and its object."""
    local = []
    for k in samples:
        local += [
            drawing.corners(q[k]),
            traj.arrays[f"p_{suffix}"][k],
            _object_tips(
                traj.arrays[f"center_{suffix}"][k],
                traj.arrays[f"axes_{suffix}"][k],
                traj.arrays[f"semi_axes_{suffix}"][k],
            ),
        ]
    return np.vstack(local)


def _auto_spacing(left: np.ndarray, right: np.ndarray) -> float:
    """The spacing of two sides (their extents in scene axes, each about its own origin) that
    puts ``right`` a gap to the right (+x) of ``left``."""
    return float(left[:, 0].max() - right[:, 0].min()) + _GAP


def _pose_geometry(vis: meshcat.Visualizer, drawing: _HandDrawing, q: np.ndarray) -> list[str]:
    """Place the hand's geometry nodes at ``q`` (with their mesh scales); returns the hand's
    root and geometry nodes."""
    placements = drawing.geometry_placements(q)
    for node, M, s in zip(drawing.geom_nodes, placements, drawing.scales, strict=True):
        vis[node].set_transform(_transform(M.rotation, M.translation, s))
    return [drawing.root, *drawing.geom_nodes]


def _load_object(
    vis: meshcat.Visualizer,
    node: str,
    side: str,
    center: np.ndarray,
    axes: np.ndarray,
    semi: np.ndarray,
) -> None:
    """A side's virtual object: a translucent unit sphere, scaled and turned into place."""
    obj_mat = mg.MeshPhongMaterial(
        color=_rgb_int(_OBJECT_COLOR[side]),
        opacity=_OBJECT_OPACITY,
        transparent=True,
        depthWrite=False,
    )
    vis[node].set_object(mg.Sphere(1.0), obj_mat)
    vis[node].set_transform(_object_transform(center, axes, semi))


def _load_path(vis: meshcat.Visualizer, node: str, side: str, centers: np.ndarray) -> None:
    """The path of a side's object centre (T x 3) as a line."""
    keep = frame_indices(len(centers), _MAX_PATH_POINTS)
    line = mg.Line(
        mg.PointsGeometry(np.ascontiguousarray(centers[keep].T, dtype=np.float32)),
        mg.LineBasicMaterial(color=_rgb_int(_PATH_COLOR[side]), linewidth=2.0),
    )
    vis[node].set_object(line)


def _load_side(
    vis: meshcat.Visualizer,
    drawing: _HandDrawing,
    traj: Trajectory,
    suffix: str,
    point_radius: float,
) -> list[str]:
    """Points, object and path of one side, at the first sample; returns the nodes created."""
    side = drawing.side
    p = traj.arrays[f"p_{suffix}"]
    # Reference points lie inside the fingertips: drawn last and without depth test, so that
    # they show through the hand like markers.
    point_mat = mg.MeshPhongMaterial(
        color=_rgb_int(_POINT_COLOR[side]), transparent=True, opacity=1.0, depthTest=False
    )
    for node, pos in zip(drawing.point_nodes, p[0], strict=True):
        vis[node].set_object(mg.Sphere(point_radius), point_mat)
        vis[node].set_transform(_translation(pos))
    _load_object(
        vis,
        drawing.object_node,
        side,
        traj.arrays[f"center_{suffix}"][0],
        traj.arrays[f"axes_{suffix}"][0],
        traj.arrays[f"semi_axes_{suffix}"][0],
    )
    _load_path(vis, drawing.path_node, side, traj.arrays[f"center_{suffix}"])
    return [*drawing.point_nodes, drawing.object_node, drawing.path_node]


def _clip_frames(t: np.ndarray, idx: np.ndarray, speed: float) -> tuple[np.ndarray, float]:
    """Animation frame numbers of the samples ``idx`` of times ``t`` [s] at ``speed``, and the
    clip's frame rate; samples one frame apart when the times do not advance."""
    t = np.asarray(t, dtype=float)
    span = float(t[idx[-1]] - t[idx[0]])
    fps = 30.0
    frames = (t[idx] - t[idx[0]]) * fps / speed if span > 0 else np.arange(idx.size, dtype=float)
    return frames, fps


def _animate_object(
    fv: AnimationFrameVisualizer,
    node: str,
    center: np.ndarray,
    axes: np.ndarray,
    semi: np.ndarray,
) -> None:
    """One animation frame of an object: its pose, and its semi-axes as the node's scale (an
    animation's transform carries no scale)."""
    fv[node].set_transform(_transform(_rotation_of(axes), center))
    fv[node].set_property("scale", "vector3", _semi_axes(semi).tolist())


def _animate_hand(
    fv: AnimationFrameVisualizer,
    drawing: _HandDrawing,
    traj: Trajectory,
    suffix: str,
    q: np.ndarray,
    k: int,
) -> None:
    """One animation frame of a hand at sample ``k``: geometry at ``q``, points, object."""
    for node, M in zip(drawing.geom_nodes, drawing.geometry_placements(q), strict=True):
        fv[node].set_transform(_transform(M.rotation, M.translation))
    for node, pos in zip(drawing.point_nodes, traj.arrays[f"p_{suffix}"][k], strict=True):
        fv[node].set_transform(_translation(pos))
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
        _aim_camera(vis, eye, float(scene_pts[:, 2].min() - center[2]) - 0.01)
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
    _check_trajectory(traj, human, robot)
    _check_options(spacing, speed, point_radius)
    colors = {
        "human": _color(human_color, "human_color"),
        "robot": _color(robot_color, "robot_color"),
    }
    idx = frame_indices(len(traj), max_frames)

    vis[SCENE_ROOT].delete()
    drawings = {
        "human": _HandDrawing(vis, "human", human, colors["human"]),
        "robot": _HandDrawing(vis, "robot", robot, colors["robot"]),
    }
    suffix = {"human": "h", "robot": "r"}
    q = {"human": traj.q_h, "robot": traj.q_r}

    # Each hand turned by hand_frame (then the display turn), its object's start centre at the
    # origin: its extent over a few frames of the motion (geometry boxes, points, object).
    rotations = {side: _placed(d.hand.hand_frame) for side, d in drawings.items()}
    samples = _layout_samples(idx)
    extents = {
        side: (
            _hand_extent(d, traj, suffix[side], q[side], samples)
            - traj.arrays[f"center_{suffix[side]}"][0]
        )
        @ rotations[side].T
        for side, d in drawings.items()
    }
    if spacing is None:  # side by side with a gap, the robot to the right (+x)
        spacing = _auto_spacing(extents["human"], extents["robot"])
    offsets = {"human": np.zeros(3), "robot": np.array([spacing, 0.0, 0.0])}
    placements = {
        side: _transform(
            rotations[side],
            offsets[side] - rotations[side] @ traj.arrays[f"center_{suffix[side]}"][0],
        )
        for side in drawings
    }
    scene_pts = np.vstack([extents[side] + offsets[side] for side in drawings])
    center, eye = _view(scene_pts)

    paths: list[str] = []
    vis[SCENE_ROOT].set_transform(_translation(-center))
    for side, d in drawings.items():
        vis[d.root].set_transform(placements[side])
        paths += _pose_geometry(vis, d, q[side][0])
        paths += _load_side(vis, d, traj, suffix[side], point_radius)

    # The animation: geometry placements, points and objects at the chosen samples.
    frames, fps = _clip_frames(traj.t, idx, speed)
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
