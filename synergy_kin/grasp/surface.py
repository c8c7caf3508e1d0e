"""Points on the surface of a :class:`~synergy_kin.grasp.objects.GraspObject` (a sphere or a
box) and their derivatives: what a Gauss-Newton placement of contacts on an object steps with
(:func:`synergy_kin.paper.place_points_on_object`).

A box's faces are numbered by its local axes: face ``f`` has the outward normal ``+R[:, f // 2]``
for even ``f`` and ``-R[:, f // 2]`` for odd ``f`` (``R`` the object's rotation), so faces 0 and 1
are the ends of its local x. Units: metres, points in the hand's base frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin._math import skew
from synergy_kin.errors import GeometryError
from synergy_kin.grasp._checks import FloatArray
from synergy_kin.grasp.objects import GraspObject

__all__ = ["inward_normals", "nearest_faces", "signed_distance", "surface_targets"]

#: The kinds whose surface targets are defined here.
_SURFACE_KINDS = ("sphere", "box")


def _points(obj: GraspObject, points: ArrayLike) -> FloatArray:
    if obj.kind not in _SURFACE_KINDS:
        raise GeometryError(
            f"surface targets are defined on a sphere or a box, not a {obj.kind}; place the "
            "contacts on one of those"
        )
    return np.asarray(points, dtype=float).reshape(-1, 3)


def _local(obj: GraspObject, pts: FloatArray) -> FloatArray:
    """Coordinates along the object's axes, relative to its centre [m]."""
    return (pts - obj.center) @ obj.rotation


def _half_sides(obj: GraspObject) -> FloatArray:
    return 0.5 * np.asarray(obj.size, dtype=float)


def nearest_faces(obj: GraspObject, points: ArrayLike) -> tuple[int, ...]:
    """The box face nearest to each point (largest coordinate relative to the half side); -1 for
    a sphere."""
    pts = _points(obj, points)
    if obj.kind == "sphere":
        return tuple(-1 for _ in pts)
    loc = _local(obj, pts) / _half_sides(obj)
    axis = np.argmax(np.abs(loc), axis=1)
    neg = loc[np.arange(len(loc)), axis] < 0
    return tuple(int(2 * a + n) for a, n in zip(axis, neg, strict=True))


def _faces(obj: GraspObject, pts: FloatArray, faces: Sequence[int] | None) -> tuple[int, ...]:
    out = nearest_faces(obj, pts) if faces is None else tuple(int(f) for f in faces)
    if len(out) != len(pts) or any(not 0 <= f < 6 for f in out):
        raise GeometryError(f"give one box face (0..5) per point, got {out}")
    return out


def surface_targets(
    obj: GraspObject,
    points: ArrayLike,
    faces: Sequence[int] | None = None,
    margin: float = 0.0,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The target of each point on the object's surface, and its derivatives.

    A sphere's target is the radial projection. A box's is the projection on the point's face
    (``faces``, default the nearest), its other two coordinates kept ``margin`` of the half side
    inside the face's edges.

    Parameters
    ----------
    obj
        A sphere or a box.
    points
        The points (n, 3) [m].
    faces
        A box face (0..5) per point; default the nearest.
    margin
        Fraction of the half side that box targets keep inside the edges, in [0, 1).

    Returns
    -------
    targets : ndarray, (n, 3)
    d_point : ndarray, (n, 3, 3)
        d target_i / d p_i.
    d_center : ndarray, (n, 3, 3)
        d target_i / d centre (the object translated).
    d_rotation : ndarray, (n, 3, 3)
        d target_i / d omega for the object rotated by ``omega`` about its centre (zero for a
        sphere).
    """
    pts = _points(obj, points)
    n = pts.shape[0]
    eye = np.eye(3)
    d_rot = np.zeros((n, 3, 3))
    if obj.kind == "sphere":
        radius = obj.size[0]
        rel = pts - obj.center
        dist = np.linalg.norm(rel, axis=1)
        if np.any(dist <= 1e-12):
            raise GeometryError("a contact sits at the sphere's centre; no radial direction")
        u = rel / dist[:, None]
        d_pt = (radius / dist)[:, None, None] * (eye - u[:, :, None] * u[:, None, :])
        return obj.center + radius * u, d_pt, eye - d_pt, d_rot
    chosen = _faces(obj, pts, faces)
    axes, half = obj.rotation, _half_sides(obj)
    loc = _local(obj, pts)
    inner = half * (1.0 - margin)
    m = np.clip(loc, -inner, inner)
    free = (np.abs(loc) < inner).astype(float)
    for i, f in enumerate(chosen):
        a = f // 2
        m[i, a] = half[a] if f % 2 == 0 else -half[a]
        free[i, a] = 0.0
    tgt = obj.center + m @ axes.T
    d_pt = np.einsum("ak,ik,bk->iab", axes, free, axes)
    for i in range(n):
        d_rot[i] = -skew(axes @ m[i]) + d_pt[i] @ skew(pts[i] - obj.center)
    return tgt, d_pt, eye - d_pt, d_rot


def inward_normals(
    obj: GraspObject, points: ArrayLike, faces: Sequence[int] | None = None
) -> FloatArray:
    """Unit contact normals (n, 3) into the object at surface points: radial on a sphere, the
    face's (``faces``, default the nearest) on a box."""
    pts = _points(obj, points)
    if obj.kind == "sphere":
        rel = obj.center - pts
        return rel / np.linalg.norm(rel, axis=1)[:, None]
    chosen = _faces(obj, pts, faces)
    signs = np.array([1.0 if f % 2 == 0 else -1.0 for f in chosen])
    return -signs[:, None] * obj.rotation[:, [f // 2 for f in chosen]].T


def signed_distance(obj: GraspObject, points: ArrayLike) -> FloatArray:
    """Signed distance of points to the surface [m] (negative inside)."""
    pts = _points(obj, points)
    if obj.kind == "sphere":
        return np.linalg.norm(pts - obj.center, axis=1) - obj.size[0]
    q = np.abs(_local(obj, pts)) - _half_sides(obj)
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    return outside + np.minimum(q.max(axis=1), 0.0)
