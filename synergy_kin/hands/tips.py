"""Fingertips: which links of a hand's tree end its fingers, and where on them the tip is.

A finger ends where its last movable joint does: below that joint only fixed joints follow, and
the leaf links hanging there are the finger's end (a tip frame, a pad, the distal link itself).
Links that only fixed joints connect to the palm, the forearm or the root (an IMU, a camera, an
``ee_link``) are in no finger. Of a finger's leaves the one farthest from its last joint is the
tip. When that point is on the last joint's axis (a distal link with no tip frame: the link's
origin is its joint's), the joint would not move it; the tip then goes to the far end of the
link's geometry along the finger (boxes, cylinders, spheres, and meshes whose files are found),
or stays at the origin when the link has no geometry. Every choice is noted with its reason.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import yourdfpy

from synergy_kin.errors import FrameError
from synergy_kin.hands.description import resolve_mesh

__all__ = ["TipChoice", "finger_ends", "choose_tips"]

# A point closer than this to a joint's axis is not moved by the joint [m].
_ON_AXIS = 1e-6
# Points on a cylinder's end circles sampled for its far end.
_CIRCLE = 16


@dataclass(frozen=True)
class TipChoice:
    """A fingertip: a point fixed in a frame, and why it was chosen.

    Attributes
    ----------
    frame
        The leaf link the tip is fixed in.
    offset
        The tip in that frame [m] (zero: the frame's origin).
    joint
        The finger's last movable joint.
    reason
        Why this point (for ``inspect`` and the notes).
    """

    frame: str
    offset: tuple[float, float, float]
    joint: str
    reason: str


def finger_ends(joints: Sequence[yourdfpy.Joint], hand: str) -> dict[str, list[str]]:
    """For each finger's last movable joint (declaration order), the leaf links below it.

    ``joints`` are the hand's joints (below its root link), in declaration order.
    """
    children: dict[str, list[yourdfpy.Joint]] = {}
    for joint in joints:
        children.setdefault(joint.parent, []).append(joint)

    def below(link: str) -> tuple[bool, list[str]]:
        """Whether a movable joint is below ``link``, and the leaves fixed to it."""
        moving, leaves = False, []
        for joint in children.get(link, []):
            sub_moving, sub_leaves = below(joint.child)
            moving = moving or sub_moving or joint.type != "fixed"
            if joint.type == "fixed" and not sub_moving:
                leaves += sub_leaves or [joint.child]
        return moving, leaves

    ends: dict[str, list[str]] = {}
    for joint in joints:
        if joint.type == "fixed":
            continue
        moving, leaves = below(joint.child)
        if not moving:  # the finger's last movable joint
            ends[joint.name] = leaves or [joint.child]
    if not ends:
        raise FrameError(
            f"{hand} has no fingertip candidates (no movable joint with a link below it); name "
            "the reference frames"
        )
    return ends


def choose_tips(
    structure: yourdfpy.URDF,
    joints: Sequence[yourdfpy.Joint],
    model: pin.Model,
    q_open: np.ndarray,
    package_dirs: Sequence[str],
    source: Path | None,
    hand: str,
) -> tuple[TipChoice, ...]:
    """The tip of every finger (see the module docstring), with the hand at the open posture
    ``q_open`` (Pinocchio's configuration vector)."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q_open)
    previous = _previous_movable(joints)
    tips = []
    for joint_name, leaves in finger_ends(joints, hand).items():
        if not all(model.existFrame(leaf) for leaf in leaves):
            continue
        jid = model.getJointId(joint_name)
        origin = data.oMi[jid].translation
        axis = data.oMi[jid].rotation @ _axis(joints, joint_name)
        reach = [
            _axis_distance(_frame(model, data, leaf).translation, origin, axis) for leaf in leaves
        ]
        best = int(np.argmax(reach))
        leaf = leaves[best]
        if reach[best] > _ON_AXIS:
            why = f"leaf link {leaf}, {1e3 * reach[best]:.1f} mm from the axis of {joint_name}"
            tips.append(TipChoice(leaf, (0.0, 0.0, 0.0), joint_name, why))
            continue
        placement = _frame(model, data, leaf)
        base = _finger_base(model, data, previous.get(joint_name), origin)
        along = placement.rotation.T @ (origin - base)  # the finger's direction, in the leaf frame
        far = _far_end(structure.link_map[leaf], along, package_dirs, source)
        if far is None:
            why = (
                f"leaf link {leaf} has no tip frame nor geometry: its origin, on {joint_name}'s "
                "axis"
            )
            tips.append(TipChoice(leaf, (0.0, 0.0, 0.0), joint_name, why))
        else:
            offset = (float(far[0]), float(far[1]), float(far[2]))
            why = (
                f"leaf link {leaf} has no tip frame (its origin is on {joint_name}'s axis): the "
                f"far end of its geometry, {1e3 * float(np.linalg.norm(far)):.1f} mm along the "
                "finger"
            )
            tips.append(TipChoice(leaf, offset, joint_name, why))
    if not tips:
        raise FrameError(f"{hand} has no fingertip frames in its model; name the reference frames")
    return tuple(tips)


def _frame(model: pin.Model, data: pin.Data, name: str) -> pin.SE3:
    return data.oMf[model.getFrameId(name)]


def _axis(joints: Sequence[yourdfpy.Joint], name: str) -> np.ndarray:
    joint = next(j for j in joints if j.name == name)
    axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    return axis / np.linalg.norm(axis)


def _axis_distance(point: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> float:
    rel = point - origin
    return float(np.linalg.norm(rel - (rel @ axis) * axis))


def _previous_movable(joints: Sequence[yourdfpy.Joint]) -> dict[str, str | None]:
    """Each movable joint's nearest movable ancestor joint (None at the top of the tree)."""
    by_child = {j.child: j for j in joints}
    out: dict[str, str | None] = {}
    for joint in joints:
        link, found = joint.parent, None
        while link in by_child and found is None:
            parent = by_child[link]
            found = parent.name if parent.type != "fixed" else None
            link = parent.parent
        out[joint.name] = found
    return out


def _finger_base(
    model: pin.Model, data: pin.Data, previous: str | None, origin: np.ndarray
) -> np.ndarray:
    """Where the finger's direction starts: the previous movable joint, else the model's
    origin (a one-joint finger)."""
    if previous is None or not model.existJointName(previous):
        return np.zeros(3) if np.linalg.norm(origin) > _ON_AXIS else origin - np.array([0, 0, 1])
    return data.oMi[model.getJointId(previous)].translation


def _far_end(
    link: yourdfpy.Link, along: np.ndarray, package_dirs: Sequence[str], source: Path | None
) -> np.ndarray | None:
    """The far end of the link's geometry along ``along`` (link frame [m]): the point on the
    geometry's central line where its extent along the finger ends; None without geometry."""
    norm = float(np.linalg.norm(along))
    if norm <= _ON_AXIS:
        return None
    d = along / norm
    points = [
        p
        for item in [*link.collisions, *link.visuals]
        if item.geometry is not None
        for p in [_geometry_points(item, package_dirs, source)]
        if p is not None and len(p)
    ]
    if not points:
        return None
    cloud = np.vstack(points)
    centre = 0.5 * (cloud.min(axis=0) + cloud.max(axis=0))
    reach = float((cloud @ d).max())
    return centre + (reach - centre @ d) * d


def _geometry_points(
    item: yourdfpy.Visual | yourdfpy.Collision, package_dirs: Sequence[str], source: Path | None
) -> np.ndarray | None:
    """Points spanning a visual or collision element, in its link's frame [m]."""
    g = item.geometry
    if g.box is not None:
        half = 0.5 * np.asarray(g.box.size, dtype=float)
        signs = [[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        local = np.array(signs, dtype=float) * half
    elif g.cylinder is not None:  # along its local z
        t = np.linspace(0.0, 2.0 * np.pi, _CIRCLE, endpoint=False)
        ring = np.column_stack([np.cos(t), np.sin(t)]) * g.cylinder.radius
        h = 0.5 * g.cylinder.length
        local = np.vstack([np.column_stack([ring, np.full(_CIRCLE, z)]) for z in (-h, h)])
    elif g.sphere is not None:
        local = np.vstack([np.eye(3), -np.eye(3)]) * g.sphere.radius
    elif g.mesh is not None:
        vertices = _mesh_vertices(g.mesh, package_dirs, source)
        if vertices is None:
            return None
        local = vertices
    else:
        return None
    T = np.asarray(item.origin, dtype=float) if item.origin is not None else np.eye(4)
    return local @ T[:3, :3].T + T[:3, 3]


def _mesh_vertices(
    mesh: yourdfpy.Mesh, package_dirs: Sequence[str], source: Path | None
) -> np.ndarray | None:
    path = resolve_mesh(mesh.filename, package_dirs, source)
    if path is None:
        return None
    import trimesh  # imported here: only meshes need it, and it is slow to import

    try:
        loaded = trimesh.load(str(path), force="mesh")
    except Exception:  # trimesh raises assorted errors on unreadable files
        return None
    vertices = np.asarray(getattr(loaded, "vertices", ()), dtype=float)
    if vertices.ndim != 2 or vertices.shape[1] != 3 or not len(vertices):
        return None
    scale = np.ones(3) if mesh.scale is None else np.broadcast_to(mesh.scale, (3,))
    return vertices * scale
