"""Capsules fitted to a link's visual geometry, for the links a URDF gives no collision geometry.

A capsule (a cylinder with hemispherical ends) is the usual stand-in for a finger link in
self-collision checks: cheap, smooth, and close to the link's shape. The fit takes the visual
geometry's points (a mesh's vertices, a primitive's corners and rims) in the link's frame: its
axis is their principal direction, its radius the 75th percentile of their distances from that
axis (a fit to the surface, not a bound around its corners), its length their extent along the
axis less the two end caps.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from synergy_kin.hands.model import HandModel

__all__ = ["shape_points", "fitted_capsule", "add_fitted_capsules"]

#: The share of the points inside the fitted radius.
RADIUS_QUANTILE = 0.75


def shape_points(geometry: coal.CollisionGeometry) -> np.ndarray:
    """Points on a coal shape's surface in its own frame (k, 3) [m]: a mesh's vertices, a box's
    corners and face centres, a cylinder's or capsule's rims, a sphere's poles; empty for other
    shapes."""
    if isinstance(geometry, coal.Box):
        h = np.asarray(geometry.halfSide, dtype=float)
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        faces = np.vstack([np.eye(3), -np.eye(3)])
        return np.vstack([signs, faces]) * h
    if isinstance(geometry, coal.Sphere):
        return float(geometry.radius) * np.vstack([np.eye(3), -np.eye(3)])
    if isinstance(geometry, coal.Cylinder | coal.Capsule):
        r, half = float(geometry.radius), float(geometry.halfLength)
        if isinstance(geometry, coal.Capsule):
            half += r
        angles = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
        ring = np.column_stack([r * np.cos(angles), r * np.sin(angles), np.zeros(16)])
        return np.vstack([ring + [0.0, 0.0, z] for z in (-half, half)])
    if hasattr(geometry, "vertices") and geometry.num_vertices > 0:
        return np.asarray(geometry.vertices(), dtype=float).reshape(-1, 3)
    return np.zeros((0, 3))


def fitted_capsule(points: np.ndarray) -> tuple[coal.Capsule, pin.SE3] | None:
    """The capsule fitted to ``points`` (k, 3) [m, the link's frame] and its placement in that
    frame (its axis along the placement's z); None for fewer than two distinct points."""
    pts = np.asarray(points, dtype=float)
    if pts.shape[0] < 2:
        return None
    centre = pts.mean(axis=0)
    rel = pts - centre
    _, s, vt = np.linalg.svd(rel, full_matrices=False)
    if s[0] <= 0.0:
        return None
    axis = vt[0]
    along = rel @ axis
    radial = np.linalg.norm(rel - np.outer(along, axis), axis=1)
    radius = max(float(np.quantile(radial, RADIUS_QUANTILE)), 1e-4)
    lo, hi = float(along.min()), float(along.max())
    length = max(hi - lo - 2.0 * radius, 0.0)
    centre = centre + 0.5 * (lo + hi) * axis
    z = axis
    x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    rotation = np.column_stack([x, np.cross(z, x), z])
    return coal.Capsule(radius, length), pin.SE3(rotation, centre)


def add_fitted_capsules(hand: HandModel, collision: pin.GeometryModel) -> pin.GeometryModel:
    """``collision`` with a fitted capsule added for every link that has visual geometry but
    no collision geometry (each link's visual shapes fitted together)."""
    covered = {obj.parentFrame for obj in collision.geometryObjects}
    try:
        visual = hand.geometry_model("visual", meshes=not hand.missing_meshes)
    except Exception:  # a visual model that cannot be built adds nothing
        return collision
    by_frame: dict[int, list[pin.GeometryObject]] = {}
    for obj in visual.geometryObjects:
        if obj.parentFrame not in covered:
            by_frame.setdefault(int(obj.parentFrame), []).append(obj)
    for frame, objects in by_frame.items():
        # the shapes' points in the frame of their parent joint, as the placements are
        points = np.vstack(
            [
                shape_points(obj.geometry) @ obj.placement.rotation.T + obj.placement.translation
                for obj in objects
            ]
        )
        fit = fitted_capsule(points)
        if fit is None:
            continue
        capsule, placement = fit
        name = f"{hand.model.frames[frame].name}_capsule"
        collision.addGeometryObject(
            pin.GeometryObject(name, int(objects[0].parentJoint), frame, placement, capsule)
        )
    return collision
