"""The object a hand grasps: :class:`GraspObject`, a primitive or a mesh with its pose, as a
coal collision geometry, and :func:`parse_object`, its command-line spelling. It is the one object
of the project's grasps: the closures (:mod:`synergy_kin.grasp.closing`), the paper's hand-placed
set-ups (their contacts put on a sphere's or a box's surface, :mod:`synergy_kin.grasp.surface`)
and the posture corpus of the default synergies.

Units are SI: sizes and positions in metres, angles in radians. The pose is the object frame's
placement in the hand's base frame (the frame of :meth:`synergy_kin.Hand.kinematics`). A sphere,
box and cylinder are centred on their frame's origin, a cylinder's axis along its local z (coal's
conventions); a mesh keeps its file's coordinates and is replaced by its convex hull, so that its
distances are signed (coal's distance to a triangle soup is zero, not negative, when it overlaps).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from synergy_kin._math import rotation
from synergy_kin._text import counted
from synergy_kin.errors import ConfigurationError, UsageError

__all__ = ["OBJECT_SHAPES", "GraspObject", "convex_points", "parse_object", "pose_from_xyz_rpy"]

#: The kinds of object and the number of size values each takes (a mesh: its file).
OBJECT_SHAPES: dict[str, int] = {"sphere": 1, "box": 3, "cylinder": 2, "mesh": 0}

_SPELLING = "sphere:R | box:X,Y,Z | cylinder:R,L | mesh:FILE (sizes in metres)"


def pose_from_xyz_rpy(values: Sequence[float] | np.ndarray) -> np.ndarray:
    """The 4 x 4 pose of ``x, y, z [m], roll, pitch, yaw [rad]`` (``R = Rz(yaw) Ry(pitch)
    Rx(roll)``, Pinocchio's and URDF's convention)."""
    x, y, z, roll, pitch, yaw = (float(v) for v in values)
    T = np.eye(4)
    T[:3, :3] = pin.rpy.rpyToMatrix(roll, pitch, yaw)
    T[:3, 3] = (x, y, z)
    return T


def _as_pose(pose: Any) -> np.ndarray:
    """A read-only 4 x 4 rigid transform from a 4 x 4 array, an ``(R, p)`` pair or None."""
    T: np.ndarray
    if pose is None:
        T = np.eye(4)
    elif isinstance(pose, tuple) and len(pose) == 2:
        T = np.eye(4)
        try:
            T[:3, :3] = np.asarray(pose[0], dtype=float)
            T[:3, 3] = np.asarray(pose[1], dtype=float).reshape(3)
        except (TypeError, ValueError):
            raise ConfigurationError(
                "object pose (R, p) must be a 3 x 3 rotation and 3 coordinates [m]"
            ) from None
    else:
        try:
            T = np.array(pose, dtype=float)
        except (TypeError, ValueError):
            T = np.zeros(0)
        if T.shape != (4, 4):
            raise ConfigurationError(
                f"object pose has shape {T.shape}, expected (4, 4) or a pair (R, p); give the "
                "object frame in the hand's base frame"
            )
    R = rotation(T[:3, :3])
    if R is None or not np.all(np.isfinite(T)) or not np.allclose(T[3], (0.0, 0.0, 0.0, 1.0)):
        raise ConfigurationError(
            "object pose is not a rigid transform (finite, R orthonormal with det +1, last row "
            "0 0 0 1); give a rotation and a position [m]"
        )
    T[:3, :3] = R
    T.setflags(write=False)
    return T


@dataclass(frozen=True, eq=False)
class GraspObject:
    """An object to grasp: its kind, sizes and pose in the hand's base frame.

    Parameters
    ----------
    kind
        ``"sphere"``, ``"box"``, ``"cylinder"`` or ``"mesh"``.
    size
        Sphere: ``(radius,)``; box: edge lengths along its local x, y, z; cylinder:
        ``(radius, length)``, axis along its local z [m]; mesh: ``()``.
    pose
        The object frame in the hand's base frame: a 4 x 4 transform or a pair ``(R, p)``;
        default identity.
    path
        The mesh file of a ``"mesh"`` (any format coal's assimp loader reads: STL, OBJ, DAE, ...).
    """

    kind: str
    size: tuple[float, ...] = ()
    pose: Any = None
    path: str | None = None
    _convex: Any = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = OBJECT_SHAPES.get(self.kind)
        if n is None:
            raise ConfigurationError(f"unknown object kind {self.kind!r}; use {_SPELLING}")
        size = tuple(float(s) for s in self.size)
        if len(size) != n or not all(math.isfinite(s) and s > 0 for s in size):
            raise ConfigurationError(
                f"a {self.kind} needs {counted(n, 'finite size value')} > 0 [m], got "
                f"{self.size!r}; "
                f"use {_SPELLING}"
            )
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "pose", _as_pose(self.pose))
        if self.kind == "mesh":
            if not self.path:
                raise ConfigurationError(f"a mesh object needs its file; use {_SPELLING}")
            object.__setattr__(self, "_convex", _load_convex(self.path))

    @property
    def rotation(self) -> np.ndarray:
        """R (3, 3): the object's axes in the hand's base frame."""
        return np.asarray(self.pose[:3, :3])

    @property
    def center(self) -> np.ndarray:
        """The object frame's origin [m, hand base frame]: a primitive's centre, the torque
        reference of :func:`synergy_kin.grasp.epsilon.ferrari_canny`."""
        return np.asarray(self.pose[:3, 3])

    @property
    def radius(self) -> float:
        """The radius [m] of the smallest sphere about :attr:`center` that holds the object (the
        sphere's radius, a box's half diagonal, ...): its characteristic size."""
        if self.kind == "sphere":
            return self.size[0]
        if self.kind == "box":
            return 0.5 * float(np.linalg.norm(self.size))
        if self.kind == "cylinder":
            return math.hypot(self.size[0], 0.5 * self.size[1])
        return float(np.linalg.norm(convex_points(self._convex), axis=1).max())

    def coal_geometry(self) -> coal.CollisionGeometry:
        """The coal shape in the object frame (a mesh: its convex hull)."""
        if self.kind == "sphere":
            return coal.Sphere(self.size[0])
        if self.kind == "box":
            return coal.Box(*self.size)
        if self.kind == "cylinder":
            return coal.Cylinder(self.size[0], self.size[1])
        return self._convex

    def moved(self, pose: Any) -> GraspObject:
        """The same object at another pose (4 x 4 or ``(R, p)``, hand base frame)."""
        return GraspObject(self.kind, self.size, pose, self.path)

    def displaced(self, translation: ArrayLike, rotation: ArrayLike | None = None) -> GraspObject:
        """The object translated by ``translation`` [m] and turned by the rotation vector
        ``rotation`` [rad, hand base frame] about its centre."""
        R = self.rotation
        if rotation is not None:
            R = pin.exp3(np.asarray(rotation, dtype=float).reshape(3)) @ R
        return self.moved((R, self.center + np.asarray(translation, dtype=float).reshape(3)))

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description: kind, sizes [m], mesh file, pose (4 x 4, hand base frame)."""
        out: dict[str, Any] = {"kind": self.kind, "size_m": list(self.size)}
        if self.path is not None:
            out["path"] = str(self.path)
        out["pose"] = np.asarray(self.pose).tolist()
        out["center_m"] = self.center.tolist()
        out["radius_m"] = self.radius
        return out


def convex_points(convex: Any) -> np.ndarray:
    """The vertices (n, 3) of a coal convex hull [m]."""
    return np.array(convex.points(), dtype=float).reshape(-1, 3)


def _load_convex(path: str) -> Any:
    """The convex hull of a mesh file (coal's loader), or a one-line error naming the fix."""
    if not Path(path).is_file():
        raise ConfigurationError(f"mesh {path} not found; give the path of a mesh file (STL, OBJ)")
    try:
        bvh = coal.MeshLoader().load(str(path), np.ones(3))
        if bvh.num_vertices < 4:
            raise ValueError("fewer than 4 vertices")
        bvh.buildConvexRepresentation(False)
        convex = bvh.convex
    except (ValueError, RuntimeError) as exc:
        reason = next((ln for ln in str(exc).splitlines() if ln.startswith("message:")), str(exc))
        reason = reason.removeprefix("message:").strip() or "unreadable"
        raise ConfigurationError(
            f"cannot read mesh {path} ({reason}); give a mesh file coal reads (STL, OBJ, DAE) "
            "with a volume"
        ) from None
    points = convex_points(convex)
    extent = points.max(axis=0) - points.min(axis=0)
    if not np.all(np.isfinite(points)) or np.min(extent) <= 0:
        raise ConfigurationError(
            f"mesh {path} is flat or not finite; give a closed mesh with a volume"
        )
    return convex


def parse_object(text: str, pose: ArrayLike | None = None) -> GraspObject:
    """The object of a command line: ``sphere:R``, ``box:X,Y,Z``, ``cylinder:R,L`` [m] or
    ``mesh:FILE``.

    Parameters
    ----------
    text
        The spelling.
    pose
        The object's pose (4 x 4 or ``(R, p)``, hand base frame); default identity.

    Returns
    -------
    GraspObject

    Raises
    ------
    UsageError
        A spelling that cannot be read (unknown kind, wrong count, not numbers, sizes <= 0 or
        not finite).
    ConfigurationError
        A mesh that cannot be read.
    """
    kind, sep, rest = str(text).partition(":")
    kind = kind.strip().lower()
    if not sep or kind not in OBJECT_SHAPES or not rest.strip():
        raise UsageError(f"--object {text!r} cannot be read; use {_SPELLING}")
    if kind == "mesh":
        return GraspObject("mesh", (), pose, rest.strip())
    try:
        size = tuple(float(v) for v in rest.split(","))
    except ValueError:
        size = ()
    n = OBJECT_SHAPES[kind]
    if len(size) != n or not all(math.isfinite(s) and s > 0 for s in size):
        raise UsageError(
            f"--object {text!r}: a {kind} takes {counted(n, 'finite size')} > 0 in metres; use "
            f"{_SPELLING}"
        )
    return GraspObject(kind, size, pose)
