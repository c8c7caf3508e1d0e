"""The grasp matrix ``G`` of hard-finger contacts and its (stiffness-weighted) right inverse."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin._math import skew
from synergy_kin.grasp._checks import (
    FloatArray,
    as_center,
    as_matrix,
    as_points,
    check_grasp_rank,
)
from synergy_kin.grasp.stiffness import stiffness_matrix

__all__ = ["grasp_matrix", "grasp_pinv"]


def grasp_matrix(points: ArrayLike, center: ArrayLike) -> FloatArray:
    """Grasp matrix of hard-finger contacts (SynGrasp's ``SGgraspMatrix``).

    ``G = [[I, I, ...], [skew(c_1 - o), skew(c_2 - o), ...]]``, so that ``G @ lambda`` is the
    wrench (force; moment about ``o``) the contact forces exert on the object, and ``G.T @ [u; w]``
    the contact-point velocities of an object twist (velocity of ``o``, angular velocity).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points ``c_i``.
    center : array_like, shape (3,)
        Object reference point ``o``.

    Returns
    -------
    ndarray, shape (6, 3n)
        Force rows dimensionless, moment rows in the length unit of the points.
    """
    pts = as_points(points, "contact points")
    ctr = as_center(center)
    n = pts.shape[0]
    g = np.zeros((6, 3 * n))
    for i, p in enumerate(pts):
        g[:3, 3 * i : 3 * i + 3] = np.eye(3)
        g[3:, 3 * i : 3 * i + 3] = skew(p - ctr)
    return g


def grasp_pinv(G: ArrayLike, Ks: ArrayLike | float | None = None) -> FloatArray:
    """Right inverse ``G^#`` of the grasp matrix: ``G @ G^# = I``.

    Parameters
    ----------
    G : array_like, shape (6, 3n)
        Grasp matrix of full row rank (at least three non-collinear contacts).
    Ks : float or array_like, optional
        Contact stiffness. Given, the stiffness-weighted inverse ``Ks G^T (G Ks G^T)^-1`` of the
        compliant grasp (``G^+_K`` of :func:`quasistatic_maps`); omitted, the Moore-Penrose
        pseudo-inverse ``G^T (G G^T)^-1``. They coincide for ``Ks = c I``.

    Returns
    -------
    ndarray, shape (3n, 6)
    """
    g = as_matrix(G, "grasp matrix G", rows=6)
    ks = stiffness_matrix(1.0 if Ks is None else Ks, g.shape[1], "contact stiffness Ks")
    gkg = g @ ks @ g.T
    check_grasp_rank(gkg)
    return ks @ g.T @ np.linalg.inv(gkg)
