"""Browser view of a mapping run: both hands and their virtual objects, played in meshcat.

The scene shows the paradigmatic (human) hand and the robot hand side by side, each turned by its
``hand_frame`` so that both appear in the same anatomical orientation: fingers up, palms towards
the default camera, the robot ``spacing`` metres to the right of the human (+x). Each hand is drawn
with its own link geometry (Pinocchio's visual model: primitives for the project's hands, the
URDF's meshes for e.g. Allegro) in one colour family (human: skin tone, robot: blue), with its
reference points as small spheres, its virtual object as a translucent ellipsoid (or sphere) that
moves and strains with the motion, and the path of the object's centre as a line. The motion plays
as a meshcat animation (play, pause, scrub and time scale in the viewer's "Animations" panel).

Two ways to look at it:

* :func:`export_html` writes one self-contained HTML file (meshcat's JavaScript and every mesh are
  embedded; no server, no network) that opens from ``file://``;
* :func:`show` starts a meshcat server on the loopback interface and returns a :class:`LiveView`
  whose ``url`` a browser opens.

:func:`build_scene` loads the scene into any ``meshcat.Visualizer``.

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

import contextlib
import html
import io
import os
import time
import warnings
import webbrowser
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import zmq
from meshcat.animation import Animation

from synergy_kin.errors import ConfigurationError, HandError, SynergyKinError
from synergy_kin.hands.hand import Hand
from synergy_kin.io.atomic import prepare_output_file, write_atomic
from synergy_kin.mapping.trajectory import Trajectory

__all__ = [
    "HUMAN_COLOR",
    "ROBOT_COLOR",
    "SCENE_ROOT",
    "SceneInfo",
    "LiveView",
    "build_scene",
    "export_html",
    "show",
    "frame_indices",
]

RGB = tuple[float, float, float]

#: Colour family of the human hand (skin tone), RGB in [0, 1].
HUMAN_COLOR: RGB = (0.93, 0.71, 0.57)
#: Colour family of the robot hand (steel blue), RGB in [0, 1].
ROBOT_COLOR: RGB = (0.30, 0.52, 0.90)
#: Name of the scene's root node under meshcat's ``/meshcat``.
SCENE_ROOT = "synergy_kin"

# Everything else drawn, per side: points, object (translucent), centre path.
_POINT_COLOR = {"human": (0.72, 0.16, 0.10), "robot": (0.08, 0.16, 0.55)}
_OBJECT_COLOR = {"human": (1.00, 0.86, 0.20), "robot": (0.20, 0.85, 0.78)}
_PATH_COLOR = {"human": (0.65, 0.30, 0.05), "robot": (0.05, 0.35, 0.55)}
_OBJECT_OPACITY = 0.35

# Common hand frame -> scene: common y (along the fingers) up, common z (back of the hand) away
# from the camera, common x (thumb -> little finger) towards -x. The camera looks along +y, so a
# right hand shows its palm with the thumb on the viewer's right, as one's own right hand held up.
_DISPLAY = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
_CAMERA_DIRECTION = np.array([-0.3, -1.0, 0.5])  # from the scene centre towards the camera
_CAMERA_FOV = np.radians(75.0)  # meshcat's default perspective camera (vertical field of view)
# Pinocchio's MeshcatVisualizer warns (instead of raising) with these when it cannot draw a link.
_LOAD_PROBLEMS = ("not supported", "Unsupported", "Unknown mesh", "Error while loading")
_GAP = 0.04  # between the two hands when spacing is automatic [m]
_MAX_PATH_POINTS = 2000
_SERVER_TIMEOUT_MS = 60_000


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


# ------------------------------------------------------------------------------------ helpers
def _rgb_int(rgb: Sequence[float]) -> int:
    r, g, b = (int(round(255 * float(np.clip(c, 0.0, 1.0)))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


def _color(value: Sequence[float] | None, what: str) -> np.ndarray | None:
    if value is None:
        return None
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape not in ((3,), (4,)) or not np.all((arr >= 0) & (arr <= 1)):
        raise ConfigurationError(f"{what} must be 3 (RGB) or 4 (RGBA) numbers in [0, 1]")
    return arr[:3]


def _shaded(family: np.ndarray | None, urdf_rgba: np.ndarray) -> np.ndarray:
    """The hand's colour family, lighter or darker as the URDF colour is (keeps the URDF alpha).

    ``family=None`` keeps the URDF colour as it is.
    """
    rgba = np.asarray(urdf_rgba, dtype=float).copy()
    if family is None:
        return rgba
    lum = float(np.dot([0.2126, 0.7152, 0.0722], np.clip(rgba[:3], 0, 1)))
    rgba[:3] = np.clip(family * (0.85 + 0.3 * (lum - 0.5)), 0.0, 1.0)
    return rgba


def _rotation_of(axes: np.ndarray) -> np.ndarray:
    """The nearest proper rotation to a 3 x 3 matrix of (nearly) orthonormal columns."""
    u, _, vt = np.linalg.svd(np.asarray(axes, dtype=float))
    R = u @ vt
    if np.linalg.det(R) < 0:
        u[:, -1] *= -1.0
        R = u @ vt
    return R


def _transform(R: np.ndarray, p: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R if scale is None else R * np.asarray(scale, dtype=float)[None, :]
    T[:3, 3] = p
    return T


def _translation(p: Sequence[float]) -> np.ndarray:
    return _transform(np.eye(3), np.asarray(p, dtype=float))


def _semi_axes(s: np.ndarray) -> np.ndarray:
    """Semi-axes drawn: at least 2 % of the largest and 0.5 mm, so a flat object stays visible."""
    s = np.abs(np.asarray(s, dtype=float))
    return np.maximum(s, max(0.02 * float(s.max(initial=0.0)), 5e-4))


def _node_name(label: str) -> str:
    return label.replace("/", "_") or "_"


def _check_trajectory(traj: Trajectory, human: Hand, robot: Hand) -> None:
    n = len(traj)
    expect = {
        "q_h": (n, human.nq),
        "q_r": (n, robot.nq),
        "p_h": (n, human.n_points, 3),
        "p_r": (n, robot.n_points, 3),
        "center_h": (n, 3),
        "center_r": (n, 3),
        "semi_axes_h": (n, 3),
        "semi_axes_r": (n, 3),
        "axes_h": (n, 3, 3),
        "axes_r": (n, 3, 3),
    }
    for key, shape in expect.items():
        arr = traj.arrays.get(key)
        if arr is None or np.shape(arr) != shape:
            got = "missing" if arr is None else f"shape {np.shape(arr)}"
            raise ConfigurationError(
                f"trajectory array {key} is {got}, expected {shape} for {human.name} -> "
                f"{robot.name}; pass the hands the trajectory was made with"
            )
        if not np.all(np.isfinite(arr)):
            raise ConfigurationError(
                f"trajectory array {key} contains NaN or inf; it cannot be shown"
            )


def _skeleton(hand: Hand) -> pin.GeometryModel:
    """Stick geometry (a cylinder per link segment, a sphere per joint) for a hand whose URDF has
    no visual geometry."""
    import coal

    model = hand.model
    segments: list[tuple[int, np.ndarray]] = []  # (joint, end point in the joint's frame)
    for j in range(1, model.njoints):
        segments.append((model.parents[j], model.jointPlacements[j].translation.copy()))
    ends = [(f, np.zeros(3)) for f in hand.tip_frames]
    ends += [(r.frame, np.asarray(r.offset, dtype=float)) for r in hand.reference_points]
    for name, offset in ends:
        if model.existFrame(name):
            frame = model.frames[model.getFrameId(name)]
            segments.append((frame.parentJoint, frame.placement.act(offset)))
    lengths = [float(np.linalg.norm(p)) for _, p in segments if np.linalg.norm(p) > 1e-6]
    radius = float(np.clip(0.12 * np.median(lengths), 0.002, 0.008)) if lengths else 0.005
    gm = pin.GeometryModel()
    grey = np.array([0.7, 0.7, 0.7, 1.0])
    for j in range(1, model.njoints):
        obj = pin.GeometryObject(f"joint_{j}", j, pin.SE3.Identity(), coal.Sphere(1.3 * radius))
        obj.meshColor = grey
        gm.addGeometryObject(obj)
    for i, (joint, end) in enumerate(segments):
        length = float(np.linalg.norm(end))
        if length <= 1e-6:
            continue
        rot = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), end / length)
        placement = pin.SE3(rot.toRotationMatrix(), 0.5 * end)
        obj = pin.GeometryObject(f"link_{i}", joint, placement, coal.Cylinder(radius, length))
        obj.meshColor = grey
        gm.addGeometryObject(obj)
    return gm


def _visual_model(hand: Hand) -> pin.GeometryModel:
    """The hand's visual geometry, checked for what meshcat can draw."""
    gm = hand.geometry_model("visual")  # raises HandError on unresolvable meshes
    if gm.ngeoms == 0:
        return _skeleton(hand)
    for obj in gm.geometryObjects:
        path = obj.meshPath
        if not path or path.upper() in ("BOX", "SPHERE", "CYLINDER", "CAPSULE", "CONE"):
            continue
        if not os.path.isfile(path):
            raise HandError(
                f"mesh {path!r} of {hand.name} ({obj.name}) is not a file; install the hand's "
                "mesh package or give its directory in package_dirs"
            )
    return gm


def _box_corners(geometry: Any) -> np.ndarray:
    """The 8 corners of a coal geometry's local bounding box (its origin if it has none)."""
    try:
        geometry.computeLocalAABB()
        lo = np.asarray(geometry.aabb_local.min_, dtype=float)
        hi = np.asarray(geometry.aabb_local.max_, dtype=float)
    except (AttributeError, RuntimeError):
        return np.zeros((1, 3))
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        return np.zeros((1, 3))
    return np.array(
        [
            [(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]]
            for i in (0, 1)
            for j in (0, 1)
            for k in (0, 1)
        ]
    )


def _placed(R_hand: np.ndarray) -> np.ndarray:
    """Rotation from a hand's base frame to the scene: hand_frame, then the display turn."""
    return _DISPLAY @ R_hand


class _HandDrawing:
    """One hand of the scene: its Pinocchio visualizer and the nodes it animates."""

    def __init__(
        self,
        vis: meshcat.Visualizer,
        side: str,
        hand: Hand,
        color: np.ndarray | None,
    ) -> None:
        from pinocchio.visualize import MeshcatVisualizer

        self.side, self.hand = side, hand
        self.root = f"{SCENE_ROOT}/{side}"
        self.geom = _visual_model(hand)
        for obj in self.geom.geometryObjects:
            obj.meshColor = _shaded(color, obj.meshColor)
        self.gdata = pin.GeometryData(self.geom)
        self.data = hand.model.createData()
        self.viz = MeshcatVisualizer(
            hand.model, None, self.geom, data=self.data, visual_data=self.gdata
        )
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            self.viz.initViewer(viewer=vis, open=False, loadModel=False)
            self.viz.loadViewerModel(rootNodeName=self.root)
        problems = [
            str(w.message)
            for w in caught
            if issubclass(w.category, UserWarning)
            and any(k in str(w.message) for k in _LOAD_PROBLEMS)
        ]
        if problems:
            first = " ".join(problems[0].split())
            raise HandError(
                f"meshcat cannot draw the geometry of {hand.name} ({first}); give the links "
                "STL, OBJ or DAE meshes or primitive shapes"
            )
        self.geom_nodes = [
            self.viz.getViewerNodeName(obj, pin.GeometryType.VISUAL)
            for obj in self.geom.geometryObjects
        ]
        self.scales = [np.asarray(obj.meshScale, dtype=float) for obj in self.geom.geometryObjects]
        self.boxes = [_box_corners(obj.geometry) for obj in self.geom.geometryObjects]
        self.point_nodes = [f"{self.root}/points/{_node_name(n)}" for n in hand.point_names]
        self.object_node = f"{self.root}/object"
        self.path_node = f"{self.root}/path"

    def geometry_placements(self, q: np.ndarray) -> list[pin.SE3]:
        """Placements of the geometry objects in the hand's base frame at ``q`` (hand order)."""
        qp = self.hand.to_pinocchio(q)
        pin.forwardKinematics(self.hand.model, self.data, qp)
        pin.updateGeometryPlacements(self.hand.model, self.data, self.geom, self.gdata)
        return [self.gdata.oMg[i].copy() for i in range(self.geom.ngeoms)]

    def corners(self, q: np.ndarray) -> np.ndarray:
        """Corners (k x 3) of the geometry objects' bounding boxes in the base frame at ``q``."""
        out = []
        for M, box, scale in zip(self.geometry_placements(q), self.boxes, self.scales, strict=True):
            out.append((box * scale) @ M.rotation.T + M.translation)
        return np.vstack(out) if out else np.zeros((0, 3))


def _object_transform(center: np.ndarray, axes: np.ndarray, semi: np.ndarray) -> np.ndarray:
    return _transform(_rotation_of(axes), center, _semi_axes(semi))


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
    obj_mat = mg.MeshPhongMaterial(
        color=_rgb_int(_OBJECT_COLOR[side]),
        opacity=_OBJECT_OPACITY,
        transparent=True,
        depthWrite=False,
    )
    vis[drawing.object_node].set_object(mg.Sphere(1.0), obj_mat)
    vis[drawing.object_node].set_transform(
        _object_transform(
            traj.arrays[f"center_{suffix}"][0],
            traj.arrays[f"axes_{suffix}"][0],
            traj.arrays[f"semi_axes_{suffix}"][0],
        )
    )
    centers = traj.arrays[f"center_{suffix}"]
    keep = frame_indices(len(centers), _MAX_PATH_POINTS)
    line = mg.Line(
        mg.PointsGeometry(np.ascontiguousarray(centers[keep].T, dtype=np.float32)),
        mg.LineBasicMaterial(color=_rgb_int(_PATH_COLOR[side]), linewidth=2.0),
    )
    vis[drawing.path_node].set_object(line)
    return [*drawing.point_nodes, drawing.object_node, drawing.path_node]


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
    if spacing is not None and not (np.isfinite(spacing) and spacing >= 0):
        raise ConfigurationError(f"spacing must be a finite distance >= 0 [m], got {spacing!r}")
    if not (np.isfinite(speed) and speed > 0):
        raise ConfigurationError(f"speed must be a positive number, got {speed!r}")
    if not (np.isfinite(point_radius) and point_radius > 0):
        raise ConfigurationError(f"point_radius must be positive [m], got {point_radius!r}")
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
    extents: dict[str, np.ndarray] = {}
    for side, d in drawings.items():
        sx, R = suffix[side], rotations[side]
        c0 = traj.arrays[f"center_{sx}"][0]
        local = []
        for k in idx[np.unique(np.linspace(0, idx.size - 1, min(idx.size, 12)).astype(int))]:
            c = traj.arrays[f"center_{sx}"][k]
            tips = (
                _rotation_of(traj.arrays[f"axes_{sx}"][k])
                * _semi_axes(traj.arrays[f"semi_axes_{sx}"][k])
            ).T
            local += [d.corners(q[side][k]), traj.arrays[f"p_{sx}"][k], c + tips, c - tips]
        extents[side] = (np.vstack(local) - c0) @ R.T
    if spacing is None:  # side by side with a gap, the robot to the right (+x)
        spacing = float(extents["human"][:, 0].max() - extents["robot"][:, 0].min()) + _GAP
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
        for node, M, s in zip(
            d.geom_nodes, d.geometry_placements(q[side][0]), d.scales, strict=True
        ):
            vis[node].set_transform(_transform(M.rotation, M.translation, s))
        paths += [d.root, *d.geom_nodes]
        paths += _load_side(vis, d, traj, suffix[side], point_radius)

    # The animation: geometry placements, points and objects at the chosen samples.
    t = np.asarray(traj.t, dtype=float)
    span = float(t[idx[-1]] - t[idx[0]])
    fps = 30.0
    frames = (t[idx] - t[idx[0]]) * fps / speed if span > 0 else np.arange(idx.size, dtype=float)
    anim = Animation(default_framerate=fps)
    animated: list[str] = []
    for d in drawings.values():
        animated += [*d.geom_nodes, *d.point_nodes, d.object_node]
    for frame, k in zip(frames, idx, strict=True):
        with anim.at_frame(vis, float(frame)) as fv:
            for side, d in drawings.items():
                sx = suffix[side]
                for node, M in zip(d.geom_nodes, d.geometry_placements(q[side][k]), strict=True):
                    fv[node].set_transform(_transform(M.rotation, M.translation))
                for node, pos in zip(d.point_nodes, traj.arrays[f"p_{sx}"][k], strict=True):
                    fv[node].set_transform(_translation(pos))
                T = _transform(
                    _rotation_of(traj.arrays[f"axes_{sx}"][k]), traj.arrays[f"center_{sx}"][k]
                )
                fv[d.object_node].set_transform(T)
                fv[d.object_node].set_property(
                    "scale", "vector3", _semi_axes(traj.arrays[f"semi_axes_{sx}"][k]).tolist()
                )
    vis.set_animation(anim, play=play, repetitions=1_000_000 if loop else 1)

    if camera:
        _aim_camera(vis, eye, float(scene_pts[:, 2].min() - center[2]) - 0.01)
    prefix = vis.path.lower().rstrip("/")
    return SceneInfo(
        paths=tuple(f"{prefix}/{p}" for p in [SCENE_ROOT, *paths]),
        animated=tuple(f"{prefix}/{p}" for p in animated),
        frame_indices=idx,
        fps=fps,
        duration=float(frames[-1] / fps),
        placements=placements,
        animation=anim,
    )


def _view(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def _aim_camera(vis: meshcat.Visualizer, eye: np.ndarray, floor_z: float) -> None:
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


# ----------------------------------------------------------------------------- meshcat server
@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence meshcat's prints (it announces its URL on stdout)."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield


def _start_server() -> meshcat.Visualizer:
    """A meshcat.Visualizer with its own zmq + web server on 127.0.0.1 (a subprocess)."""
    try:
        with _quiet():
            vis = meshcat.Visualizer()
    except (RuntimeError, OSError, zmq.ZMQError) as exc:
        msg = " ".join(str(exc).split())
        raise SynergyKinError(
            f"cannot start the meshcat server ({msg}); check that ports 6000+ and 7000+ on "
            "127.0.0.1 are free"
        ) from None
    sock = vis.window.zmq_socket
    sock.setsockopt(zmq.RCVTIMEO, _SERVER_TIMEOUT_MS)
    sock.setsockopt(zmq.SNDTIMEO, _SERVER_TIMEOUT_MS)
    sock.setsockopt(zmq.LINGER, 0)
    return vis


def _stop_server(vis: meshcat.Visualizer) -> None:
    window = vis.window
    with contextlib.suppress(Exception):
        window.zmq_socket.close(linger=0)
    proc = getattr(window, "server_proc", None)
    if proc is not None and proc.poll() is None:
        proc.kill()
        with contextlib.suppress(Exception):
            proc.wait(timeout=10)
    if proc is not None:
        for stream in (proc.stdout, proc.stderr):
            with contextlib.suppress(Exception):
                stream.close()


def _server_call(what: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
    try:
        return fn(*args, **kwargs)
    except zmq.Again:
        raise SynergyKinError(
            f"the meshcat server did not answer while {what} within "
            f"{_SERVER_TIMEOUT_MS // 1000} s; try again"
        ) from None


def _title(traj: Trajectory, human: Hand, robot: Hand) -> str:
    method = traj.meta.get("method", "")
    return f"synergy_kin: {human.name} -> {robot.name}" + (f" ({method})" if method else "")


def export_html(
    traj: Trajectory,
    human: Hand,
    robot: Hand,
    path: str | Path,
    **options: Any,
) -> Path:
    """Write the scene and its animation as one self-contained HTML file.

    The page embeds meshcat's viewer (JavaScript) and every mesh and command of the scene; it
    needs no server and no network and opens from ``file://``. A temporary meshcat server on
    127.0.0.1 is started to assemble it (``Visualizer.static_html()``) and stopped again. The
    file is written to a temporary sibling and renamed, so a failure leaves no partial file.

    Parameters
    ----------
    traj, human, robot
        As :func:`build_scene`.
    path
        The HTML file to write (replaced if it exists); its directory must exist.
    **options
        Keyword arguments of :func:`build_scene` (``spacing``, ``max_frames``, ``speed``,
        ``loop``, ``play``, ``human_color``, ``robot_color``, ``point_radius``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        ``path`` is a directory or its directory cannot be created or written.
    HandError, ConfigurationError
        As :func:`build_scene`.
    """
    path = prepare_output_file(path, "HTML output")
    _check_trajectory(traj, human, robot)  # before a server is started for nothing
    vis = _start_server()
    try:
        _server_call("loading the scene", build_scene, vis, traj, human, robot, **options)
        page = _server_call("exporting the scene", vis.static_html)
    finally:
        _stop_server(vis)
    page = page.replace(
        "<title>MeshCat</title>", f"<title>{html.escape(_title(traj, human, robot))}</title>", 1
    )
    write_atomic(path, page, "HTML output")
    return path


@dataclass
class LiveView:
    """A running meshcat server showing a scene; close it with :meth:`close` (or ``with``).

    Attributes
    ----------
    url
        The viewer's address (``http://127.0.0.1:PORT/static/``).
    visualizer
        The ``meshcat.Visualizer`` connected to the server (send more to it if you like).
    info
        What :func:`build_scene` loaded.
    """

    url: str
    visualizer: meshcat.Visualizer = field(repr=False)
    info: SceneInfo = field(repr=False)
    _closed: bool = field(default=False, repr=False)

    def close(self) -> None:
        """Stop the server (idempotent)."""
        if not self._closed:
            _stop_server(self.visualizer)
            self._closed = True

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return self._closed

    def serve_forever(self, poll: float = 0.5) -> None:
        """Keep the server up until Ctrl-C (KeyboardInterrupt) or its process ends, then close.

        Returns normally on Ctrl-C, so a command line can exit with status 0.
        """
        proc = getattr(self.visualizer.window, "server_proc", None)
        try:
            while not self._closed and (proc is None or proc.poll() is None):
                time.sleep(poll)
        except KeyboardInterrupt:
            pass
        finally:
            self.close()

    def __enter__(self) -> LiveView:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def show(
    traj: Trajectory,
    human: Hand,
    robot: Hand,
    *,
    open_browser: bool = False,
    **options: Any,
) -> LiveView:
    """Start a meshcat server on 127.0.0.1, load the scene and its animation, return its URL.

    The server is a subprocess that lives until :meth:`LiveView.close` (or the end of this
    Python process). Every browser that opens ``LiveView.url`` gets the whole scene.

    Parameters
    ----------
    traj, human, robot
        As :func:`build_scene`.
    open_browser
        Also open the URL in the default web browser (``webbrowser.open``).
    **options
        Keyword arguments of :func:`build_scene`.

    Returns
    -------
    LiveView
        ``url``, the visualizer, the scene info; ``close()`` stops the server,
        ``serve_forever()`` blocks until Ctrl-C.
    """
    _check_trajectory(traj, human, robot)
    vis = _start_server()
    try:
        info = _server_call("loading the scene", build_scene, vis, traj, human, robot, **options)
    except BaseException:
        _stop_server(vis)
        raise
    view = LiveView(url=vis.url(), visualizer=vis, info=info)
    if open_browser:
        webbrowser.open(view.url, new=2)
    return view
