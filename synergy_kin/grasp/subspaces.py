"""What the synergies control: internal forces ``range(P)`` and rigid-body motions ``null(P)``.

Both come from the SVD of the contact-force map ``P`` of
:func:`~synergy_kin.grasp.quasistatic_maps`, with one rank threshold, :data:`RANK_RTOL`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import MappingError
from synergy_kin.grasp._checks import FloatArray, as_matrix, freeze, positive
from synergy_kin.grasp.quasistatic import QuasistaticMaps

__all__ = ["RANK_RTOL", "internal_force_basis", "RigidBodyMotions", "rigid_body_motions"]

RANK_RTOL: float = 1e-9
"""Relative singular-value threshold of :func:`internal_force_basis` and
:func:`rigid_body_motions`.

A direction counts as part of ``range(P)`` when its singular value exceeds ``RANK_RTOL`` times the
largest one. Genuine directions of the synergy-actuated grasp sit within a few decades of the
largest (the smallest, the 6th of the paradigmatic hand's 4-tip grasp with 7 Santello synergies,
is 0.076 of it), while directions that exist only through rounding sit near 1e-13 (the 7th
singular value of that grasp's 12 x 7 map, whose range lies in the 6-dimensional null space of
``G``). Octave's ``rank`` default (``max(m, n) * eps * s_max``, 2.7e-15 relative here) would keep
such noise; 1e-9 lies decades away from both.
"""


def _rank_rtol(rtol: float) -> float:
    x = positive(rtol, "rank tolerance rtol")
    if x >= 1.0:
        raise MappingError(f"rank tolerance rtol must be < 1, got {rtol!r}; use e.g. {RANK_RTOL}")
    return x


def _svd_rank(s: FloatArray, rtol: float) -> int:
    if s.size == 0 or s[0] <= 0.0:
        return 0
    return int(np.sum(s > rtol * s[0]))


def internal_force_basis(
    P: ArrayLike, rtol: float = RANK_RTOL, max_rank: int | None = None
) -> FloatArray:
    """Controllable internal forces: an orthonormal basis ``E`` of ``range(P)``.

    The columns of ``P`` are internal forces (``G P = 0``: they exert no wrench), so ``E`` spans
    the contact forces the synergies can impose (SynGrasp: ``E = ima(P)``). Computed from the SVD
    of ``P``; the basis is unique only up to an orthogonal change (compare projectors ``E E^T``).

    Parameters
    ----------
    P : array_like, shape (nl, nz)
        Contact-force map of :func:`quasistatic_maps`.
    rtol : float
        Relative singular-value threshold (:data:`RANK_RTOL`).
    max_rank : int, optional
        Upper bound on the rank (e.g. ``nl - 6``, the dimension of ``null(G)``); the
        directions beyond it are dropped as rounding noise.

    Returns
    -------
    ndarray, shape (nl, r)
        Left singular vectors of the r retained singular values, largest first.
    """
    p = as_matrix(P, "contact-force map P")
    rtol = _rank_rtol(rtol)
    u, s, _ = np.linalg.svd(p, full_matrices=False)
    r = _svd_rank(s, rtol)
    if max_rank is not None:
        r = min(r, max(int(max_rank), 0))
    return u[:, :r].copy()


@dataclass(frozen=True, eq=False)
class RigidBodyMotions:
    """Synergy reference changes that move the grasped object without changing contact forces.

    ``dz_r`` in ``null(P)`` changes no contact force, hence (for invertible ``Ks``) deforms no
    contact: hand and object move together rigidly, ``J Q dz_r = G^T V dz_r`` (SynGrasp's
    ``SGrbMotions``). Arrays are read-only; k = dim null(P).

    Attributes
    ----------
    dz : ndarray, (nz, k)
        Orthonormal basis of ``null(P)`` (synergy reference changes, SynGrasp's ``Zrb``).
    object_motion : ndarray, (6, k)
        ``V dz``: displacement of ``o`` and rotation of the object (``Urb``).
    joint_motion : ndarray, (nq, k)
        ``Q dz``: joint displacements (``Qrb``).
    synergy_motion : ndarray, (nz, k)
        ``Y dz``: actual synergy changes (``Zarb``).
    """

    dz: FloatArray
    object_motion: FloatArray
    joint_motion: FloatArray
    synergy_motion: FloatArray

    def __post_init__(self) -> None:
        freeze(self, ("dz", "object_motion", "joint_motion", "synergy_motion"))


def rigid_body_motions(maps: QuasistaticMaps, rtol: float = RANK_RTOL) -> RigidBodyMotions:
    """Rigid-body object motions reachable through the synergies at constant contact forces.

    Parameters
    ----------
    maps : QuasistaticMaps
    rtol : float
        Relative singular-value threshold deciding ``rank(P)`` (:data:`RANK_RTOL`).

    Returns
    -------
    RigidBodyMotions
        ``dz`` spans the right singular vectors of ``P`` beyond its numerical rank.
    """
    rtol = _rank_rtol(rtol)
    p = maps.P
    _, s, vt = np.linalg.svd(p, full_matrices=True)
    r = _svd_rank(s, rtol)
    dz = vt[r:].T.copy()
    return RigidBodyMotions(dz, maps.V @ dz, maps.Q @ dz, maps.Y @ dz)
