"""The Ferrari–Canny grasp quality ε (L1 metric) over linearised Coulomb friction cones:
:func:`ferrari_canny` and its :class:`EpsilonQuality`.

Each contact's friction cone (friction coefficient μ, hard-finger contact) is replaced by the
pyramid of ``m`` edges ``f_ij = n_i + μ (cos θ_j t1_i + sin θ_j t2_i)``, ``θ_j = 2π j / m``: forces
of unit normal component, so that the primitive wrenches span the grasps whose normal forces sum
to at most 1 (Ferrari and Canny's L1 metric, GraspIt!'s convention). An edge's wrench about the
object's centre ``c`` is ``(f, (p - c) × f / L)``: the torque divided by a length ``L`` (default:
the object's characteristic size, e.g. a sphere's radius) so that forces and torques weigh alike
and ε does not depend on the length unit. ε is the distance from the origin to the boundary of
the convex hull of all edge wrenches (scipy's Qhull in 6-D): the largest wrench of every
direction the grasp resists with unit total normal force. It is 0 when the origin is not inside
the hull (no force closure), and for degenerate sets (fewer than 7 wrenches, or wrenches in a
hyperplane), which Qhull refuses.

The cone is inscribed in the circular one: ε is a lower bound of the circular cone's, tending to
it as ``m`` grows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import ConvexHull, QhullError

from synergy_kin.errors import GeometryError
from synergy_kin.grasp._checks import FloatArray, as_points, freeze, unit_rows

__all__ = ["EpsilonQuality", "ferrari_canny", "primitive_wrenches"]

#: An origin closer than this to a facet plane (relative to the wrenches' size) is on the hull's
#: boundary: Qhull's facet offsets carry round-off of this order.
BOUNDARY_RTOL = 1e-12


@dataclass(frozen=True, eq=False)
class EpsilonQuality:
    """The result of :func:`ferrari_canny`. Arrays read-only.

    Attributes
    ----------
    epsilon : float
        ε (L1), in units of the wrenches (force, torque / ``length``); 0 without force closure.
    force_closure : bool
        Whether the origin is strictly inside the hull (ε > 0).
    wrenches : ndarray, (n m, 6)
        The primitive wrenches, contact by contact, ``m`` edges each.
    length : float
        The torque scale ``L`` [m].
    """

    epsilon: float
    force_closure: bool
    wrenches: FloatArray
    length: float

    def __post_init__(self) -> None:
        freeze(self, ("wrenches",))


def _tangents(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents (n, 3) each, orthogonal to each normal and to each other."""
    # the coordinate axis least aligned with each normal gives a well-conditioned cross product
    axis = np.eye(3)[np.argmin(np.abs(normals), axis=1)]
    t1 = np.cross(normals, axis)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(normals, t1)


def primitive_wrenches(
    points: ArrayLike,
    normals: ArrayLike,
    center: ArrayLike,
    *,
    mu: float = 0.5,
    edges: int = 8,
    length: float = 1.0,
) -> FloatArray:
    """The wrenches (n edges, 6) of the friction pyramids' edges (see the module documentation).

    Parameters
    ----------
    points, normals : array_like, (n, 3)
        Contact points and normals into the object (normalised here).
    center : array_like, (3,)
        The point torques are taken about.
    mu : float
        Friction coefficient (>= 0).
    edges : int
        Edges of each pyramid (>= 3).
    length : float
        Torque scale [m] (> 0).

    Returns
    -------
    ndarray, (n edges, 6)
        ``(f, (p - c) × f / length)`` per edge, contact by contact.
    """
    p = as_points(points, "contact points")
    n = unit_rows(as_points(normals, "contact normals"), "contact normals")
    c = np.asarray(center, dtype=float).reshape(-1)
    if n.shape != p.shape or c.shape != (3,) or not np.all(np.isfinite(c)):
        raise GeometryError(
            f"give one normal per contact point ({p.shape}, {n.shape}) and a centre of 3 finite "
            "coordinates"
        )
    good_length = bool(np.isfinite(length) and length > 0)
    if not (np.isfinite(mu) and mu >= 0) or int(edges) < 3 or not good_length:
        raise GeometryError(
            f"friction mu {mu!r} must be >= 0, edges {edges!r} >= 3 and length {length!r} > 0"
        )
    t1, t2 = _tangents(n)
    theta = 2.0 * np.pi * np.arange(int(edges)) / int(edges)
    f = (
        n[:, None, :]
        + mu * np.cos(theta)[None, :, None] * t1[:, None, :]
        + mu * np.sin(theta)[None, :, None] * t2[:, None, :]
    )  # (n, m, 3)
    torque = np.cross((p - c)[:, None, :], f) / length
    return np.concatenate([f, torque], axis=2).reshape(-1, 6)


def ferrari_canny(
    points: ArrayLike,
    normals: ArrayLike,
    center: ArrayLike,
    *,
    mu: float = 0.5,
    edges: int = 8,
    length: float | None = None,
) -> EpsilonQuality:
    """Ferrari–Canny ε (L1) of hard-finger contacts with linearised friction cones.

    Parameters
    ----------
    points, normals : array_like, (n, 3)
        Contact points [m] and unit normals *into* the object.
    center : array_like, (3,)
        The object's centre, about which torques are taken [m].
    mu : float
        Friction coefficient (default 0.5).
    edges : int
        Edges of each linearised cone (default 8).
    length : float, optional
        Torque scale [m]; default the largest distance of a contact from ``center`` (the radius
        of a sphere the contacts lie on). Pass the object's characteristic size (e.g.
        :attr:`synergy_kin.grasp.objects.GraspObject.radius`) to compare grasps of one object.

    Returns
    -------
    EpsilonQuality
    """
    p = as_points(points, "contact points")
    c = np.asarray(center, dtype=float).reshape(-1)
    if length is None:
        reach = float(np.linalg.norm(p - c, axis=1).max()) if c.shape == (3,) else 0.0
        length = reach if reach > 0 else 1.0
    w = primitive_wrenches(p, normals, center, mu=mu, edges=edges, length=length)
    eps = _hull_depth(w)
    return EpsilonQuality(eps, eps > 0, w, float(length))


def _hull_depth(w: np.ndarray) -> float:
    """The distance from the origin to the boundary of the convex hull of ``w`` (rows), 0 when
    the origin is not strictly inside or the hull is not full-dimensional."""
    if w.shape[0] <= w.shape[1]:
        return 0.0
    try:
        hull = ConvexHull(w)
    except QhullError:  # flat or too few points: no interior, no force closure
        return 0.0
    # each facet is {x : a . x + b = 0}, |a| = 1, the hull on the side a . x + b <= 0: the
    # origin's distance to it is -b, negative when the origin is outside
    depth = float(-hull.equations[:, -1].max())
    scale = float(np.abs(w).max())
    return depth if depth > BOUNDARY_RTOL * scale else 0.0
