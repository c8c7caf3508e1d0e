"""The pieces every scene is built of (:mod:`.scene`, :mod:`.retarget_scene`,
:mod:`.grasp_scene`, the live views): the display turn, the animation's samples and the layout of
two sides, a hand's geometry posed, a virtual object, a centre's path, a hand's side at its first
sample, the clip's frame numbers.

Positions are in metres.
"""

from __future__ import annotations

import meshcat
import meshcat.geometry as mg
import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._transforms import (
    drawn_semi_axes,
    rotation_of,
    transform_matrix,
    translation_matrix,
)
from synergy_kin.viz.hand_drawing import HandDrawing
from synergy_kin.viz.style import (
    OBJECT_COLOR,
    OBJECT_OPACITY,
    PATH_COLOR,
    POINT_COLOR,
    rgb_int,
)

__all__ = [
    "DISPLAY",
    "HAND_GAP",
    "auto_spacing",
    "check_view_options",
    "clip_frames",
    "frame_indices",
    "hand_extent",
    "layout_samples",
    "load_object",
    "load_path",
    "load_side",
    "object_tips",
    "object_transform",
    "placed_rotation",
    "pose_geometry",
]

# Common hand frame -> scene: common y (along the fingers) up, common z (back of the hand) away
# from the camera, common x (thumb -> little finger) towards -x. The camera looks along +y, so a
# right hand shows its palm with the thumb on the viewer's right, as one's own right hand held up.
DISPLAY = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
HAND_GAP = 0.04  # between the two hands when spacing is automatic [m]
_MAX_PATH_POINTS = 2000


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


def placed_rotation(R_hand: np.ndarray) -> np.ndarray:
    """Rotation from a hand's base frame to the scene: hand_frame, then the display turn."""
    return DISPLAY @ R_hand


def object_transform(center: np.ndarray, axes: np.ndarray, semi: np.ndarray) -> np.ndarray:
    """The unit sphere's transform that makes it the object of ``center`` [m], principal
    ``axes`` (columns) and semi-axes ``semi`` [m]."""
    return transform_matrix(rotation_of(axes), center, drawn_semi_axes(semi))


def object_tips(center: np.ndarray, axes: np.ndarray, semi: np.ndarray) -> np.ndarray:
    """The 6 ends (6 x 3) of an object's drawn principal axes [m]: what bounds it."""
    tips = (rotation_of(axes) * drawn_semi_axes(semi)).T
    return np.vstack([center + tips, center - tips])


def check_view_options(spacing: float | None, speed: float, point_radius: float) -> None:
    """Raise ConfigurationError for a layout or playback option out of range."""
    if spacing is not None and not (np.isfinite(spacing) and spacing >= 0):
        raise ConfigurationError(f"spacing must be a finite distance >= 0 [m], got {spacing!r}")
    if not (np.isfinite(speed) and speed > 0):
        raise ConfigurationError(f"speed must be a positive number, got {speed!r}")
    if not (np.isfinite(point_radius) and point_radius > 0):
        raise ConfigurationError(f"point_radius must be positive [m], got {point_radius!r}")


def layout_samples(idx: np.ndarray) -> np.ndarray:
    """At most 12 of the animation's samples, spread evenly: enough to bound the motion without
    computing every frame's geometry twice."""
    return idx[np.unique(np.linspace(0, idx.size - 1, min(idx.size, 12)).astype(int))]


def hand_extent(
    drawing: HandDrawing, traj: Trajectory, suffix: str, q: np.ndarray, samples: np.ndarray
) -> np.ndarray:
    """Points (k x 3) in the hand's base frame that bound it over ``samples`` [m]: its
    geometry's boxes, its reference points and its object."""
    local = []
    for k in samples:
        local += [
            drawing.corners(q[k]),
            traj.arrays[f"p_{suffix}"][k],
            object_tips(
                traj.arrays[f"center_{suffix}"][k],
                traj.arrays[f"axes_{suffix}"][k],
                traj.arrays[f"semi_axes_{suffix}"][k],
            ),
        ]
    return np.vstack(local)


def auto_spacing(left: np.ndarray, right: np.ndarray) -> float:
    """The spacing of two sides (their extents in scene axes, each about its own origin) that
    puts ``right`` a gap to the right (+x) of ``left``."""
    return float(left[:, 0].max() - right[:, 0].min()) + HAND_GAP


def pose_geometry(vis: meshcat.Visualizer, drawing: HandDrawing, q: np.ndarray) -> list[str]:
    """Place the hand's geometry nodes at ``q`` (with their mesh scales); returns the hand's
    root and geometry nodes."""
    placements = drawing.geometry_placements(q)
    for node, M, s in zip(drawing.geom_nodes, placements, drawing.scales, strict=True):
        vis[node].set_transform(transform_matrix(M.rotation, M.translation, s))
    return [drawing.root, *drawing.geom_nodes]


def load_object(
    vis: meshcat.Visualizer,
    node: str,
    side: str,
    center: np.ndarray,
    axes: np.ndarray,
    semi: np.ndarray,
) -> None:
    """A side's virtual object: a translucent unit sphere, scaled and turned into place."""
    obj_mat = mg.MeshPhongMaterial(
        color=rgb_int(OBJECT_COLOR[side]),
        opacity=OBJECT_OPACITY,
        transparent=True,
        depthWrite=False,
    )
    vis[node].set_object(mg.Sphere(1.0), obj_mat)
    vis[node].set_transform(object_transform(center, axes, semi))


def load_path(vis: meshcat.Visualizer, node: str, side: str, centers: np.ndarray) -> None:
    """The path of a side's object centre (T x 3) as a line."""
    keep = frame_indices(len(centers), _MAX_PATH_POINTS)
    line = mg.Line(
        mg.PointsGeometry(np.ascontiguousarray(centers[keep].T, dtype=np.float32)),
        mg.LineBasicMaterial(color=rgb_int(PATH_COLOR[side]), linewidth=2.0),
    )
    vis[node].set_object(line)


def load_side(
    vis: meshcat.Visualizer,
    drawing: HandDrawing,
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
        color=rgb_int(POINT_COLOR[side]), transparent=True, opacity=1.0, depthTest=False
    )
    for node, pos in zip(drawing.point_nodes, p[0], strict=True):
        vis[node].set_object(mg.Sphere(point_radius), point_mat)
        vis[node].set_transform(translation_matrix(pos))
    load_object(
        vis,
        drawing.object_node,
        side,
        traj.arrays[f"center_{suffix}"][0],
        traj.arrays[f"axes_{suffix}"][0],
        traj.arrays[f"semi_axes_{suffix}"][0],
    )
    load_path(vis, drawing.path_node, side, traj.arrays[f"center_{suffix}"])
    return [*drawing.point_nodes, drawing.object_node, drawing.path_node]


def clip_frames(t: np.ndarray, idx: np.ndarray, speed: float) -> tuple[np.ndarray, float]:
    """Animation frame numbers of the samples ``idx`` of times ``t`` [s] at ``speed``, and the
    clip's frame rate; samples one frame apart when the times do not advance."""
    t = np.asarray(t, dtype=float)
    span = float(t[idx[-1]] - t[idx[0]])
    fps = 30.0
    frames = (t[idx] - t[idx[0]]) * fps / speed if span > 0 else np.arange(idx.size, dtype=float)
    return frames, fps
