"""The grasped objects of the tables: :class:`GraspObject`, a sphere or a cube.

A cube's surface targets keep each contact on its assigned face, a margin inside the edges; the
targets' derivatives with respect to the contact, the object's translation and its rotation are
what :func:`synergy_kin.paper.place_points_on_object` steps with.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin._math import skew
from synergy_kin.errors import GeometryError

__all__ = ["OBJECT_KINDS", "GraspObject"]

FloatArray = NDArray[np.float64]

#: Objects of the tables.
OBJECT_KINDS: tuple[str, ...] = ("sphere", "cube")


def _rotation_matrix(w: FloatArray) -> FloatArray:
    """Rodrigues: the rotation by ``|w|`` [rad] about ``w``."""
    theta = float(np.linalg.norm(w))
    if theta < 1e-15:
        return np.eye(3)
    k = skew(w / theta)
    return np.eye(3) + math.sin(theta) * k + (1.0 - math.cos(theta)) * (k @ k)


@dataclass(frozen=True, eq=False)
class GraspObject:
    """A grasped sphere or cube. Arrays are read-only.

    Attributes
    ----------
    kind : str
        ``"sphere"`` or ``"cube"``.
    center : ndarray, (3,)
        Centre [m] in the hand's base frame.
    size : float
        Sphere radius or cube side [m].
    axes : ndarray, (3, 3)
        Cube axes ``d, u, v`` as columns (identity for a sphere). Face ``f`` has the outward
        normal ``+axes[:, f // 2]`` for even ``f`` and ``-axes[:, f // 2]`` for odd ``f``: face 0
        is the finger face, face 1 the thumb face.
    face_margin : float
        Fraction of the half side that face targets keep inside the edges.
    """

    kind: str
    center: FloatArray
    size: float
    axes: FloatArray
    face_margin: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in OBJECT_KINDS:
            raise GeometryError(f"unknown object {self.kind!r}; use one of {OBJECT_KINDS}")
        for name in ("center", "axes"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if not (math.isfinite(self.size) and self.size > 0):
            raise GeometryError(f"object size must be > 0 m, got {self.size!r}")

    @property
    def half(self) -> float:
        """Half side of the cube, or radius of the sphere [m]."""
        return 0.5 * self.size if self.kind == "cube" else self.size

    def local(self, points: ArrayLike) -> FloatArray:
        """Coordinates of points (n, 3) along the object's axes, relative to its centre [m]."""
        return (np.asarray(points, dtype=float).reshape(-1, 3) - self.center) @ self.axes

    def outward_normal(self, face: int) -> FloatArray:
        """Outward unit normal of a cube face."""
        sign = 1.0 if face % 2 == 0 else -1.0
        return sign * self.axes[:, face // 2]

    def nearest_faces(self, points: ArrayLike) -> tuple[int, ...]:
        """The cube face nearest to each point (largest relative coordinate); -1 for a sphere."""
        loc = self.local(points)
        if self.kind == "sphere":
            return tuple(-1 for _ in loc)
        axis = np.argmax(np.abs(loc), axis=1)
        neg = loc[np.arange(len(loc)), axis] < 0
        return tuple(int(2 * a + n) for a, n in zip(axis, neg, strict=True))

    def surface_points(self, points: ArrayLike, faces: Sequence[int] | None = None) -> FloatArray:
        """The target of each point on the surface [m].

        Sphere: the radial projection. Cube: the projection on the point's face (``faces``,
        default the nearest), its other two coordinates kept ``face_margin`` of the half side
        inside the edges.
        """
        return self.targets(points, faces)[0]

    def targets(
        self, points: ArrayLike, faces: Sequence[int] | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Surface targets (:meth:`surface_points`) and their derivatives.

        Returns
        -------
        targets : ndarray, (n, 3)
        d_point : ndarray, (n, 3, 3)
            d target_i / d p_i.
        d_center : ndarray, (n, 3, 3)
            d target_i / d centre (the object translated).
        d_rotation : ndarray, (n, 3, 3)
            d target_i / d omega for the object rotated by ``omega`` about its centre (zero for
            a sphere).
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        n = pts.shape[0]
        eye = np.eye(3)
        d_rot = np.zeros((n, 3, 3))
        if self.kind == "sphere":
            rel = pts - self.center
            dist = np.linalg.norm(rel, axis=1)
            if np.any(dist <= 1e-12):
                raise GeometryError("a contact sits at the sphere's centre; no radial direction")
            u = rel / dist[:, None]
            d_pt = (self.size / dist)[:, None, None] * (eye - u[:, :, None] * u[:, None, :])
            return self.center + self.size * u, d_pt, eye - d_pt, d_rot
        faces = self.nearest_faces(pts) if faces is None else tuple(int(f) for f in faces)
        if len(faces) != n or any(not 0 <= f < 6 for f in faces):
            raise GeometryError(f"give one cube face (0..5) per point, got {faces}")
        loc = self.local(pts)
        inner = self.half * (1.0 - self.face_margin)
        m = np.clip(loc, -inner, inner)
        free = (np.abs(loc) < inner).astype(float)
        for i, f in enumerate(faces):
            m[i, f // 2] = self.half if f % 2 == 0 else -self.half
            free[i, f // 2] = 0.0
        tgt = self.center + m @ self.axes.T
        d_pt = np.einsum("ak,ik,bk->iab", self.axes, free, self.axes)
        for i in range(n):
            d_rot[i] = -skew(self.axes @ m[i]) + d_pt[i] @ skew(pts[i] - self.center)
        return tgt, d_pt, eye - d_pt, d_rot

    def moved(self, translation: ArrayLike, rotation: ArrayLike | None = None) -> GraspObject:
        """The object translated [m] and rotated by a rotation vector [rad] about its centre."""
        axes = self.axes
        if rotation is not None and self.kind == "cube":
            axes = _rotation_matrix(np.asarray(rotation, dtype=float)) @ axes
        return GraspObject(
            self.kind,
            self.center + np.asarray(translation, dtype=float),
            self.size,
            axes,
            self.face_margin,
        )

    def inward_normals(self, points: ArrayLike, faces: Sequence[int] | None = None) -> FloatArray:
        """Unit contact normals into the object at surface points (n, 3)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.kind == "sphere":
            rel = self.center - pts
            return rel / np.linalg.norm(rel, axis=1)[:, None]
        faces = self.nearest_faces(pts) if faces is None else faces
        return np.array([-self.outward_normal(f) for f in faces])

    def signed_distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance of points to the surface [m] (negative inside)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.kind == "sphere":
            return np.linalg.norm(pts - self.center, axis=1) - self.size
        q = np.abs(self.local(pts)) - self.half
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        return outside + np.minimum(q.max(axis=1), 0.0)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        out: dict[str, Any] = {"kind": self.kind, "center_m": self.center.tolist()}
        if self.kind == "sphere":
            out["radius_m"] = self.size
        else:
            out["side_m"] = self.size
            out["axes_columns_d_u_v"] = self.axes.tolist()
        return out
