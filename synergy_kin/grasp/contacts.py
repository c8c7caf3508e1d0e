"""Hard-finger contacts on the grasped object and the hand Jacobian at them.

Contacts are hard-finger (point contacts with friction): each transmits a 3-D force and no torque,
so the contact-force vector ``lambda`` has 3 entries per contact, contact by contact, and the
contact Jacobian 3 rows per contact.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.grasp._checks import (
    FloatArray,
    as_center,
    as_matrix,
    as_points,
    freeze,
    unit_rows,
)

__all__ = ["Contacts", "hard_finger_contacts", "contact_jacobian"]


@dataclass(frozen=True, eq=False)
class Contacts:
    """Hard-finger contacts on an object. Arrays are read-only.

    Attributes
    ----------
    points : ndarray, shape (n, 3)
        Contact points (length unit of the caller, m in the project).
    normals : ndarray, shape (n, 3)
        Unit contact normals pointing *into* the object: a pushing (compressive) contact force
        ``lambda_i`` has ``lambda_i . n_i > 0``.
    center : ndarray, shape (3,)
        Object reference point ``o`` about which ``G`` takes moments.
    """

    points: FloatArray
    normals: FloatArray
    center: FloatArray

    def __post_init__(self) -> None:
        freeze(self, ("points", "normals", "center"))

    @property
    def n(self) -> int:
        """Number of contacts."""
        return int(self.points.shape[0])


def hard_finger_contacts(
    points: ArrayLike, center: ArrayLike | None = None, normals: ArrayLike | None = None
) -> Contacts:
    """Hard-finger contacts with SynGrasp's ``SGmakeObject`` defaults.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points.
    center : array_like, shape (3,), optional
        Object centre; default the mean of the contact points.
    normals : array_like, shape (n, 3), optional
        Contact normals, into the object (normalised here); default the unit vectors from each
        contact to the centre.

    Returns
    -------
    Contacts
    """
    pts = as_points(points, "contact points")
    if center is None:
        ctr = pts.mean(axis=0)
    else:
        ctr = as_center(center)
    if normals is None:
        nrm = unit_rows(ctr - pts, "normals (centre - contact) of contacts")
    else:
        nrm = as_points(normals, "contact normals")
        if nrm.shape != pts.shape:
            raise GeometryError(
                f"contact normals have shape {nrm.shape} but the points {pts.shape}; give one "
                "normal per contact"
            )
        nrm = unit_rows(nrm, "contact normals")
    return Contacts(pts, nrm, ctr)


def contact_jacobian(jacobian: ArrayLike, points: Sequence[int] | None = None) -> FloatArray:
    """Hand Jacobian of hard-finger contacts: the rows of the contact points' velocities.

    Parameters
    ----------
    jacobian : array_like, shape (3m, nq)
        Stacked translational Jacobian of m points, 3 rows per point (x, y, z), as returned by
        :meth:`synergy_kin.Hand.kinematics` (frame LOCAL_WORLD_ALIGNED, so the rows are in the
        hand base frame like ``G``).
    points : sequence of int, optional
        Which of the m points are contacts (0-based), in contact order; default all.

    Returns
    -------
    ndarray, shape (3n, nq)
        ``J`` with ``J @ dq`` the contact-point displacements (SynGrasp's ``SGjacobianMatrix``
        for hard-finger contacts).
    """
    jac = as_matrix(jacobian, "hand Jacobian")
    if jac.shape[0] % 3 or jac.shape[0] == 0:
        raise MappingError(
            f"hand Jacobian has {jac.shape[0]} rows, not 3 per point; pass the stacked "
            "translational Jacobian of Hand.kinematics"
        )
    m = jac.shape[0] // 3
    if points is None:
        return jac.copy()
    idx = [int(i) for i in points]
    bad = [i for i in idx if not 0 <= i < m]
    if bad or not idx:
        raise MappingError(
            f"contact point indices {bad or idx} are not in 0..{m - 1}; pick points of the "
            "Jacobian's reference points"
        )
    rows = np.concatenate([np.arange(3 * i, 3 * i + 3) for i in idx])
    return jac[rows].copy()
