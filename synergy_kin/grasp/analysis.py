"""Grasp analysis of a compliant, synergy-actuated hand: hard-finger contacts, grasp matrix, the
quasistatic maps, controllable internal forces and the force-closure cost.

The quality measures of section IV of Gioioso et al. are those of SynGrasp 2.2: the linear maps of
``SGquasistaticMaps`` (Prattichizzo, Malvezzi, Bicchi, RSS 2010 / 2011) from a change of the
synergy references to object motion and contact forces, and the force-closure cost of ``SGVcost``
(Bicchi 1995; Gabiccini, Bicchi, Prattichizzo, Malvezzi, Autonomous Robots 31, 2011) minimised over
the internal forces that the synergies can control. The definitions below reproduce SynGrasp's
exactly (same signs, same stiffness placement, same penalty function).

Units. Every function is plain linear algebra and works in any consistent unit system: with lengths
in L and forces in F, the contact stiffness ``Ks`` is in F/L, the joint stiffness ``Kq`` in F L/rad,
the synergy stiffness ``Kz`` in F L per synergy unit, ``J`` in L/rad, the moment rows of ``G`` in L,
``fmin``/``fmax``/``k`` in F, and the cost in 1/F^2. The project uses SI (m, N, N/m, N m/rad).
SynGrasp works in millimetres with *numerically* unit stiffnesses (1 N/mm and 1 N mm/rad); the
same physical grasp in SI therefore has ``Ks = 1e3`` N/m and ``Kq = Kz = 1e-3`` N m/rad, and then
gives the same contact-force map ``P`` (N per synergy unit), hence the same internal-force basis,
costs and verdicts. Identity stiffnesses in metres describe a different, physically stiffer-jointed
hand (the ratio of joint to contact compliance changes by 1e6) and give a different ``P``.

Contacts are hard-finger (point contacts with friction): each transmits a 3-D force and no torque,
so the contact-force vector ``lambda`` has 3 entries per contact, contact by contact.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike, NDArray

from synergy_kin._math import skew
from synergy_kin.errors import GeometryError, MappingError, SolverError, SynergyError

__all__ = [
    "RANK_RTOL",
    "Contacts",
    "QuasistaticMaps",
    "RigidBodyMotions",
    "ForceClosureResult",
    "GraspAnalysis",
    "skew",
    "hard_finger_contacts",
    "grasp_matrix",
    "grasp_pinv",
    "contact_jacobian",
    "stiffness_matrix",
    "quasistatic_maps",
    "internal_force_basis",
    "rigid_body_motions",
    "contact_forces",
    "contact_constraints",
    "penalty",
    "force_closure_cost",
    "optimise_internal_forces",
    "analyse_grasp",
]

FloatArray = NDArray[np.float64]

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

# A contact force shorter than this (in the forces' unit, relative to fmin + fmax) is treated as
# zero when differentiating |lambda_i|: the norm has no gradient at 0 (its subgradient 0 is used).
_TINY_FORCE = 1e-12
_NEWTON_MAX_ITER = 200
_RESTARTS = 20
_TINY_COST = 1e-300


# --------------------------------------------------------------------------------------------
# Small helpers
# --------------------------------------------------------------------------------------------


def _readonly(arr: ArrayLike) -> FloatArray:
    out = np.array(arr, dtype=np.float64)
    out.flags.writeable = False
    return out


def _freeze(obj: object, names: Sequence[str]) -> None:
    for name in names:
        object.__setattr__(obj, name, _readonly(getattr(obj, name)))


def _as_array(value: ArrayLike, name: str, error: type[Exception] = MappingError) -> FloatArray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise error(f"{name} cannot be read as a float array ({exc}); pass numbers") from None
    if not np.isfinite(arr).all():
        raise error(f"{name} contains NaN or infinite values; pass finite numbers")
    return arr


def _as_matrix(
    value: ArrayLike, name: str, rows: int | None = None, cols: int | None = None
) -> FloatArray:
    arr = _as_array(value, name)
    if arr.ndim != 2 or (rows is not None and arr.shape[0] != rows):
        want = f"({rows if rows is not None else 'm'}, {cols if cols is not None else 'n'})"
        raise MappingError(f"{name} must be a matrix of shape {want}, got shape {arr.shape}")
    if cols is not None and arr.shape[1] != cols:
        raise MappingError(f"{name} must have {cols} columns, got shape {arr.shape}")
    return arr


def _as_points(points: ArrayLike, name: str) -> FloatArray:
    arr = _as_array(points, name, GeometryError)
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
        raise GeometryError(
            f"{name} must have shape (n, 3) with n >= 1, got shape {arr.shape}; pass one xyz row "
            "per contact"
        )
    return arr


def _positive(value: float, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (x > 0.0 and math.isfinite(x)):
        raise MappingError(f"{name} must be a finite number > 0, got {value!r}; fix it")
    return x


def _rank_rtol(rtol: float) -> float:
    x = _positive(rtol, "rank tolerance rtol")
    if x >= 1.0:
        raise MappingError(f"rank tolerance rtol must be < 1, got {rtol!r}; use e.g. {RANK_RTOL}")
    return x


# --------------------------------------------------------------------------------------------
# Contacts, grasp matrix, Jacobian, stiffness
# --------------------------------------------------------------------------------------------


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
        _freeze(self, ("points", "normals", "center"))

    @property
    def n(self) -> int:
        """Number of contacts."""
        return int(self.points.shape[0])


def _unit_rows(vectors: FloatArray, name: str) -> FloatArray:
    lengths = np.linalg.norm(vectors, axis=1)
    scale = max(float(lengths.max(initial=0.0)), 1.0)
    bad = np.flatnonzero(lengths <= 1e-12 * scale)
    if bad.size:
        raise GeometryError(
            f"{name} {bad.tolist()} have zero length; give non-zero normals (or move the object "
            "centre off the contact points)"
        )
    return vectors / lengths[:, None]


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
    pts = _as_points(points, "contact points")
    if center is None:
        ctr = pts.mean(axis=0)
    else:
        ctr = _as_array(center, "object centre", GeometryError).reshape(-1)
        if ctr.shape != (3,):
            raise GeometryError(
                f"object centre must have 3 coordinates, got shape {np.shape(center)}; pass x, y, z"
            )
    if normals is None:
        nrm = _unit_rows(ctr - pts, "normals (centre - contact) of contacts")
    else:
        nrm = _as_points(normals, "contact normals")
        if nrm.shape != pts.shape:
            raise GeometryError(
                f"contact normals have shape {nrm.shape} but the points {pts.shape}; give one "
                "normal per contact"
            )
        nrm = _unit_rows(nrm, "contact normals")
    return Contacts(pts, nrm, ctr)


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
    pts = _as_points(points, "contact points")
    ctr = _as_array(center, "object centre", GeometryError).reshape(-1)
    if ctr.shape != (3,):
        raise GeometryError(
            f"object centre must have 3 coordinates, got shape {np.shape(center)}; pass x, y, z"
        )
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
    g = _as_matrix(G, "grasp matrix G", rows=6)
    ks = stiffness_matrix(1.0 if Ks is None else Ks, g.shape[1], "contact stiffness Ks")
    gkg = g @ ks @ g.T
    _check_grasp_rank(gkg)
    return ks @ g.T @ np.linalg.inv(gkg)


def _check_grasp_rank(gkg: FloatArray) -> None:
    s = np.linalg.svd(gkg, compute_uv=False)
    rank = int(np.sum(s > 1e-12 * s[0])) if s[0] > 0 else 0
    if rank < 6:
        raise MappingError(
            f"the grasp matrix G has rank {rank} < 6, so the contacts cannot balance every "
            "wrench; use at least three non-collinear contacts"
        )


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
    jac = _as_matrix(jacobian, "hand Jacobian")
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


def stiffness_matrix(value: ArrayLike | float, size: int, name: str = "stiffness") -> FloatArray:
    """A symmetric positive-definite stiffness matrix from a scalar, a diagonal or a matrix.

    Parameters
    ----------
    value : float or array_like
        ``c`` (gives ``c I``), a vector of ``size`` diagonal entries, or a ``size x size`` matrix.
    size : int
        Dimension.
    name : str
        Used in error messages.

    Returns
    -------
    ndarray, shape (size, size)
    """
    arr = _as_array(value, name)
    if arr.ndim == 0:
        mat = float(arr) * np.eye(size)
    elif arr.ndim == 1 and arr.shape[0] == size:
        mat = np.diag(arr)
    elif arr.shape == (size, size):
        mat = arr.copy()
    else:
        raise MappingError(
            f"{name} has shape {arr.shape}; give a scalar, {size} diagonal entries or a "
            f"{size} x {size} matrix"
        )
    scale = max(float(np.abs(mat).max(initial=0.0)), np.finfo(float).tiny)
    if np.abs(mat - mat.T).max(initial=0.0) > 1e-9 * scale:
        raise MappingError(f"{name} is not symmetric; give a symmetric stiffness matrix")
    mat = 0.5 * (mat + mat.T)
    try:
        np.linalg.cholesky(mat)
    except np.linalg.LinAlgError:
        raise MappingError(
            f"{name} is not positive definite; give positive stiffness values"
        ) from None
    return mat


# --------------------------------------------------------------------------------------------
# Quasistatic maps
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class QuasistaticMaps:
    """Linear maps of a compliant synergy-actuated grasp (SynGrasp's ``SGquasistaticMaps``).

    For a change ``dz_r`` of the synergy references (no external load): object displacement
    ``du = V dz_r`` (translation of ``o``; rotation), contact-force change ``dlambda = P dz_r``,
    joint displacement ``dq = Q dz_r``, joint torque change ``dtau = T dz_r`` and actual synergy
    change ``dz = Y dz_r``. Arrays are read-only; shapes with ``nl = 3n`` contact-force
    components, ``nq`` joints and ``nz`` synergies.

    Attributes
    ----------
    G_K : ndarray, (nl, 6)
        ``Ks G^T (G Ks G^T)^-1``, the stiffness-weighted right inverse of ``G``.
    Pq : ndarray, (nl, nq)
        ``(I - G_K G) Ks J``: contact forces per joint displacement, object free to move.
    Vq : ndarray, (6, nq)
        ``(G Ks G^T)^-1 G Ks J``: object motion per joint displacement.
    Uq : ndarray, (nq, nq)
        ``J^T Pq + Kjq + Kju Vq``: joint torque per joint displacement (grasp stiffness seen by
        the joints; the geometric terms are zero unless given).
    X : ndarray, (nq, nq)
        ``(Uq + Kq)^-1 Kq``: actual joint displacement per joint-reference displacement.
    Z : ndarray, (nz, nz)
        ``S^T Uq X S + Ksz``.
    Y : ndarray, (nz, nz)
        ``(Z + Kz)^-1 Kz``: actual synergy change per reference change.
    V, P, Q, T : ndarray
        ``Vq X S Y`` (6, nz), ``Pq X S Y`` (nl, nz), ``X S Y`` (nq, nz), ``Uq X S Y`` (nq, nz).
    """

    G_K: FloatArray
    Pq: FloatArray
    Vq: FloatArray
    Uq: FloatArray
    X: FloatArray
    Z: FloatArray
    Y: FloatArray
    V: FloatArray
    P: FloatArray
    Q: FloatArray
    T: FloatArray

    def __post_init__(self) -> None:
        _freeze(self, ("G_K", "Pq", "Vq", "Uq", "X", "Z", "Y", "V", "P", "Q", "T"))


def quasistatic_maps(
    G: ArrayLike,
    J: ArrayLike,
    S: ArrayLike,
    Ks: ArrayLike | float = 1.0,
    Kq: ArrayLike | float = 1.0,
    Kz: ArrayLike | float = 1.0,
    *,
    Kjq: ArrayLike | None = None,
    Kju: ArrayLike | None = None,
    Ksz: ArrayLike | None = None,
) -> QuasistaticMaps:
    """Quasistatic input/output maps of a grasp actuated through synergies.

    Implements Prattichizzo, Malvezzi, Bicchi (RSS 2010) exactly as SynGrasp's
    ``SGquasistaticMaps``: ``G_K = Ks G^T (G Ks G^T)^-1``, ``Pq = (I - G_K G) Ks J``,
    ``Vq = (G Ks G^T)^-1 G Ks J``, ``Uq = J^T Pq + Kjq + Kju Vq`` (no minus sign),
    ``X = (Uq + Kq)^-1 Kq``, ``Z = S^T Uq X S + Ksz``, ``Y = (Z + Kz)^-1 Kz``, and
    ``V = Vq X S Y``, ``P = Pq X S Y``, ``Q = X S Y``, ``T = Uq X S Y``.

    Parameters
    ----------
    G : array_like, shape (6, nl)
        Grasp matrix (:func:`grasp_matrix`), full row rank.
    J : array_like, shape (nl, nq)
        Hand Jacobian at the contacts (:func:`contact_jacobian`).
    S : array_like, shape (nq, nz)
        Synergy matrix (columns: the synergies used).
    Ks, Kq, Kz : float or array_like
        Contact (nl), joint (nq) and synergy (nz) stiffness: scalar, diagonal or SPD matrix.
        Default identity (SynGrasp's default, meaningful in its mm units; see the module notes on
        units for the SI equivalent).
    Kjq, Kju, Ksz : array_like, optional
        SynGrasp's geometric stiffness terms (nq x nq, nq x 6, nz x nz); neglected (zero) by
        default, as in SynGrasp when the hand structure has none.

    Returns
    -------
    QuasistaticMaps
    """
    g = _as_matrix(G, "grasp matrix G", rows=6)
    nl = g.shape[1]
    j = _as_matrix(J, "contact Jacobian J", rows=nl)
    nq = j.shape[1]
    s = _as_array(S, "synergy matrix S", SynergyError)
    if s.ndim == 1:
        s = s.reshape(-1, 1)
    if s.ndim != 2 or s.shape[0] != nq or s.shape[1] == 0:
        raise SynergyError(
            f"synergy matrix S has shape {s.shape}, expected ({nq}, nz >= 1): one row per joint "
            "of J, one column per synergy"
        )
    nz = s.shape[1]
    ks = stiffness_matrix(Ks, nl, "contact stiffness Ks")
    kq = stiffness_matrix(Kq, nq, "joint stiffness Kq")
    kz = stiffness_matrix(Kz, nz, "synergy stiffness Kz")
    kjq = np.zeros((nq, nq)) if Kjq is None else _as_matrix(Kjq, "Kjq", nq, nq)
    kju = np.zeros((nq, 6)) if Kju is None else _as_matrix(Kju, "Kju", nq, 6)
    ksz = np.zeros((nz, nz)) if Ksz is None else _as_matrix(Ksz, "Ksz", nz, nz)

    gkg = g @ ks @ g.T
    _check_grasp_rank(gkg)
    gkg_inv = np.linalg.inv(gkg)
    g_k = ks @ g.T @ gkg_inv
    ksj = ks @ j
    pq = ksj - g_k @ (g @ ksj)
    vq = gkg_inv @ (g @ ksj)
    uq = j.T @ pq + kjq + kju @ vq
    try:
        x = np.linalg.solve(uq + kq, kq)
        xs = x @ s
        z = s.T @ uq @ xs + ksz
        y = np.linalg.solve(z + kz, kz)
    except np.linalg.LinAlgError:
        raise MappingError(
            "Uq + Kq or Z + Kz is singular (geometric stiffness terms cancel the joint or "
            "synergy stiffness); check Kjq, Kju, Ksz"
        ) from None
    xsy = xs @ y
    return QuasistaticMaps(
        G_K=g_k,
        Pq=pq,
        Vq=vq,
        Uq=uq,
        X=x,
        Z=z,
        Y=y,
        V=vq @ xsy,
        P=pq @ xsy,
        Q=xsy,
        T=uq @ xsy,
    )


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
    p = _as_matrix(P, "contact-force map P")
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
        _freeze(self, ("dz", "object_motion", "joint_motion", "synergy_motion"))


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


# --------------------------------------------------------------------------------------------
# Force-closure cost (SGVcost)
# --------------------------------------------------------------------------------------------


def _friction_args(
    mu: float, fmin: float, fmax: float, k: float
) -> tuple[float, float, float, float]:
    mu = _positive(mu, "friction coefficient mu")
    fmin = _positive(fmin, "minimum normal force fmin")
    fmax = _positive(fmax, "maximum force fmax")
    k = _positive(k, "penalty margin k")
    if fmax <= fmin:
        raise MappingError(f"fmax = {fmax:g} must exceed fmin = {fmin:g}; raise fmax")
    return mu, fmin, fmax, k


def _unit_normals(normals: ArrayLike) -> FloatArray:
    return _unit_rows(_as_points(normals, "contact normals"), "contact normals")


def contact_forces(
    y: ArrayLike,
    E: ArrayLike,
    w: ArrayLike | None = None,
    G_pinv: ArrayLike | None = None,
) -> FloatArray:
    """Contact forces ``lambda = -G^# w + E y`` (balancing the external wrench ``w`` plus
    internal forces ``E y``).

    Parameters
    ----------
    y : array_like, shape (h,)
        Coordinates of the internal forces in the basis ``E``.
    E : array_like, shape (nl, h)
        Internal-force basis (:func:`internal_force_basis`).
    w : array_like, shape (6,), optional
        External wrench on the object (force; moment about ``o``); default none.
    G_pinv : array_like, shape (nl, 6)
        Right inverse of ``G`` (:func:`grasp_pinv`); needed when ``w`` is given.

    Returns
    -------
    ndarray, shape (nl,)
    """
    e = _as_matrix(E, "internal-force basis E")
    yv = _as_array(y, "internal-force coordinates y").reshape(-1)
    if yv.shape[0] != e.shape[1]:
        raise MappingError(
            f"y has {yv.shape[0]} entries but E has {e.shape[1]} columns; give one per column"
        )
    lam = e @ yv
    if w is not None:
        wv = _as_array(w, "external wrench w").reshape(-1)
        if wv.shape != (6,):
            raise MappingError(f"external wrench w must have 6 entries, got {wv.shape[0]}")
        if G_pinv is None:
            if np.any(wv != 0.0):
                raise MappingError(
                    "an external wrench w needs the grasp matrix inverse; pass G_pinv = "
                    "grasp_pinv(G)"
                )
        else:
            gp = _as_matrix(G_pinv, "G_pinv", rows=e.shape[0], cols=6)
            lam = lam - gp @ wv
    return lam


def contact_constraints(
    forces: ArrayLike, normals: ArrayLike, *, mu: float, fmin: float, fmax: float
) -> FloatArray:
    """Contact constraint values ``sigma`` of SGVcost: a constraint holds when ``sigma < 0``.

    Rows are contacts; columns ``[fmin - l.n, |l| - fmax, alpha |l| - l.n]`` with
    ``alpha = 1 / sqrt(1 + mu^2)``: minimum normal force, maximum force magnitude, and friction
    cone (angle ``atan(mu)`` around the inward normal ``n``).

    Parameters
    ----------
    forces : array_like, shape (3n,) or (n, 3)
        Contact forces ``lambda``, contact by contact.
    normals : array_like, shape (n, 3)
        Inward contact normals (normalised here).
    mu, fmin, fmax : float
        Friction coefficient, minimum normal force, maximum force magnitude.

    Returns
    -------
    ndarray, shape (n, 3)
    """
    nrm = _unit_normals(normals)
    lam = _as_array(forces, "contact forces").reshape(-1, 3)
    if lam.shape != nrm.shape:
        raise MappingError(
            f"{lam.shape[0]} contact forces for {nrm.shape[0]} normals; give 3 force components "
            "per contact"
        )
    mu, fmin, fmax, _ = _friction_args(mu, fmin, fmax, 1.0)
    return _sigma(lam, nrm, mu, fmin, fmax)[0]


def _sigma(
    lam: FloatArray, nrm: FloatArray, mu: float, fmin: float, fmax: float
) -> tuple[FloatArray, FloatArray, float]:
    """Constraint values (n, 3), force magnitudes (n,) and alpha = cos(atan(mu))."""
    norm = np.linalg.norm(lam, axis=1)
    ln = np.einsum("ij,ij->i", lam, nrm)
    alpha = 1.0 / math.sqrt(1.0 + mu * mu)
    sigma = np.stack([fmin - ln, norm - fmax, alpha * norm - ln], axis=1)
    return sigma, norm, alpha


def penalty(sigma: ArrayLike, k: float) -> FloatArray:
    """SGVcost's penalty of constraint values, elementwise.

    ``V(s) = 1 / (2 s^2)`` for ``s < -k`` (a barrier that vanishes far inside the constraints),
    else ``a s^2 + b s + c`` with ``a = 3 / (2 k^4)``, ``b = 4 / k^3``, ``c = 3 / k^2``: the
    quadratic continues the barrier with matching value, slope and curvature at ``s = -k``
    (``V`` is C2, convex and non-decreasing), so violated constraints cost about ``1.5 s^2 / k^4``.
    """
    s = _as_array(sigma, "constraint values sigma")
    return _penalty(s, _positive(k, "penalty margin k"))[0]


def _penalty(s: FloatArray, k: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Penalty, first and second derivative."""
    a, b, c = 3.0 / (2.0 * k**4), 4.0 / k**3, 3.0 / k**2
    inside = s < -k
    si = np.where(inside, s, -k)  # safe denominators
    v = np.where(inside, 0.5 / si**2, (a * s + b) * s + c)
    dv = np.where(inside, -1.0 / si**3, 2.0 * a * s + b)
    d2v = np.where(inside, 3.0 / si**4, 2.0 * a)
    return v, dv, d2v


def force_closure_cost(
    y: ArrayLike,
    E: ArrayLike,
    normals: ArrayLike,
    *,
    mu: float = 0.8,
    fmin: float = 1.0,
    fmax: float = 30.0,
    k: float = 0.01,
    w: ArrayLike | None = None,
    G_pinv: ArrayLike | None = None,
) -> float:
    """Force-closure cost of SynGrasp's ``SGVcost`` at internal-force coordinates ``y``.

    ``cost = sum_ij penalty(sigma_ij, k)`` over contacts i and the three constraints j of
    :func:`contact_constraints`, at ``lambda = -G^# w + E y`` (:func:`contact_forces`). When
    every constraint holds with margin (``sigma < -k``) each term is below ``1 / (2 k^2)`` and
    the cost is typically O(1) (N^-2); a constraint violated by ``s`` costs about
    ``1.5 s^2 / k^4``, i.e. ~1e8 for ``k = 0.01`` and ``s ~ 1``: costs of that order mean the
    constraints cannot be met. Convex in ``y``.

    Parameters
    ----------
    y : array_like, shape (h,)
    E : array_like, shape (3n, h)
    normals : array_like, shape (n, 3)
        Inward contact normals.
    mu, fmin, fmax, k : float
        Friction coefficient, force bounds (force unit) and penalty margin (force unit). The
        defaults are those of the SynGrasp analysis in Gioioso et al. (forces in N).
    w, G_pinv
        External wrench and right inverse of ``G`` (see :func:`contact_forces`).

    Returns
    -------
    float
    """
    nrm = _unit_normals(normals)
    mu, fmin, fmax, k = _friction_args(mu, fmin, fmax, k)
    lam = contact_forces(y, E, w, G_pinv).reshape(-1, 3)
    if lam.shape != nrm.shape:
        raise MappingError(
            f"E has {3 * lam.shape[0]} rows for {nrm.shape[0]} normals; give 3 rows per contact"
        )
    sigma = _sigma(lam, nrm, mu, fmin, fmax)[0]
    return float(_penalty(sigma, k)[0].sum())


@dataclass(frozen=True, eq=False)
class ForceClosureResult:
    """Optimal internal forces of a grasp under SGVcost. Arrays are read-only.

    Attributes
    ----------
    y : ndarray, (h,)
        Optimal coordinates in the basis ``E`` used.
    cost : float
        Minimum cost.
    forces : ndarray, (3n,)
        Contact forces ``lambda = -G^# w + E y`` at the optimum.
    sigma : ndarray, (n, 3)
        Constraint values (:func:`contact_constraints`) at the optimum.
    force_closure : bool
        Whether every constraint holds with margin, ``sigma < -k``: the synergies can squeeze the
        object within friction cones and force bounds.
    iterations : int
        Newton iterations of the optimiser.
    converged : bool
        Whether the optimiser's stopping test was met (the cost is exact at ``y`` either way).
    """

    y: FloatArray
    cost: float
    forces: FloatArray
    sigma: FloatArray
    force_closure: bool
    iterations: int
    converged: bool

    def __post_init__(self) -> None:
        _freeze(self, ("y", "forces", "sigma"))


def _cost_derivatives(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
    order: int,
) -> tuple[float, FloatArray | None, FloatArray | None]:
    """Cost, gradient (order >= 1) and Hessian (order 2) in y.

    ``e3`` is E reshaped (n, 3, h), ``lam0`` the load-balancing forces (n, 3).
    """
    mu, fmin, fmax, k = params
    lam = lam0 + e3 @ y
    sigma, norm, alpha = _sigma(lam, nrm, mu, fmin, fmax)
    v, dv, d2v = _penalty(sigma, k)
    cost = float(v.sum())
    if order == 0:
        return cost, None, None
    tiny = _TINY_FORCE * (fmin + fmax)
    safe = np.where(norm > tiny, norm, 1.0)
    unit = np.where((norm > tiny)[:, None], lam / safe[:, None], 0.0)
    # d sigma_j / d lambda_i (n, 3 constraints, 3 components)
    ds = np.stack([-nrm, unit, alpha * unit - nrm], axis=1)
    # gradient: sum_ij dv_ij * ds_ij . E_i
    g_lam = np.einsum("ij,ijc->ic", dv, ds)  # (n, 3)
    grad = np.einsum("ic,ich->h", g_lam, e3)
    if order == 1:
        return cost, grad, None
    # Hessian in lambda_i: sum_j d2v ds ds^T + dv * d2sigma, d2|l| = (I - u u^T) / |l|
    h_lam = np.einsum("ij,ijc,ijd->icd", d2v, ds, ds)
    curv = np.where(norm > tiny, (dv[:, 1] + alpha * dv[:, 2]) / safe, 0.0)
    proj = np.eye(3)[None] - unit[:, :, None] * unit[:, None, :]
    h_lam += curv[:, None, None] * proj
    hess = np.einsum("ich,icd,idg->hg", e3, h_lam, e3)
    return cost, grad, hess


def optimise_internal_forces(
    E: ArrayLike,
    normals: ArrayLike,
    *,
    mu: float = 0.8,
    fmin: float = 1.0,
    fmax: float = 30.0,
    k: float = 0.01,
    w: ArrayLike | None = None,
    G_pinv: ArrayLike | None = None,
    y0: ArrayLike | None = None,
    rtol: float = 1e-12,
) -> ForceClosureResult:
    """Minimise the force-closure cost over the controllable internal forces.

    The cost is convex in ``y`` (a non-decreasing convex penalty of constraints that are convex
    in ``lambda``, which is affine in ``y``) and grows without bound as ``|y| -> inf`` (through
    ``|lambda_i| - fmax``), so it has a global minimiser and any local method finds it. This one
    runs scipy's ``trust-exact`` (Newton with an exact trust-region subproblem) with the analytic
    gradient and Hessian on the cost divided by its value at the start, restarting (rescaled)
    until the Newton decrement certifies ``cost - min <= rtol * cost``; this is robust across the
    1e-2 .. 1e11 range of SynGrasp-scale costs, where a fixed gradient tolerance is not. SynGrasp
    minimises the same function with ``fminsearch``; the minimum does not depend on the basis
    ``E`` of the same space (only ``y`` does).

    Parameters
    ----------
    E : array_like, shape (3n, h)
        Internal-force basis. ``h = 0`` is allowed: then ``y`` is empty and the cost is that of
        ``-G^# w``.
    normals : array_like, shape (n, 3)
        Inward contact normals.
    mu, fmin, fmax, k : float
        See :func:`force_closure_cost`.
    w, G_pinv
        External wrench and right inverse of ``G`` (see :func:`contact_forces`).
    y0 : array_like, shape (h,), optional
        Start. Default: the least-squares fit in ``range(E)`` of pushing forces of magnitude
        ``(fmin + fmax) / 2`` along every normal (minus the load-balancing part), which lies
        inside the friction cones whenever ``range(E)`` allows it.
    rtol : float
        Stop when the Newton decrement estimate of ``cost - min`` falls below ``rtol * cost``.

    Returns
    -------
    ForceClosureResult
    """
    e = _as_matrix(E, "internal-force basis E")
    nrm = _unit_normals(normals)
    n, h = nrm.shape[0], e.shape[1]
    if e.shape[0] != 3 * n:
        raise MappingError(
            f"E has {e.shape[0]} rows for {n} contacts; give 3 rows per contact (3n = {3 * n})"
        )
    params = _friction_args(mu, fmin, fmax, k)
    rtol = _positive(rtol, "optimiser tolerance rtol")
    lam0 = contact_forces(np.zeros(h), e, w, G_pinv).reshape(n, 3)
    e3 = e.reshape(n, 3, h)

    if y0 is None:
        target = 0.5 * (params[1] + params[2]) * nrm - lam0
        y_start = np.linalg.lstsq(e, target.reshape(-1), rcond=None)[0] if h else np.zeros(0)
    else:
        y_start = _as_array(y0, "start y0").reshape(-1)
        if y_start.shape != (h,):
            raise MappingError(f"y0 has {y_start.shape[0]} entries, E {h} columns; match them")

    iterations, converged = 0, True
    y = y_start
    if h:
        # trust-exact stops on an absolute gradient norm, which cannot express a relative cost
        # accuracy over costs from 1e-2 to 1e11: run it on the cost divided by its current value,
        # rescaling and restarting until the Newton decrement puts the cost within rtol of the
        # minimum.
        for _ in range(_RESTARTS):
            scale = max(_cost_derivatives(y, e3, lam0, nrm, params, 0)[0], _TINY_COST)

            def fun(yy: FloatArray, scale: float = scale) -> tuple[float, FloatArray]:
                c, g, _ = _cost_derivatives(yy, e3, lam0, nrm, params, 1)
                return c / scale, g / scale

            def hess(yy: FloatArray, scale: float = scale) -> FloatArray:
                return _cost_derivatives(yy, e3, lam0, nrm, params, 2)[2] / scale

            res = scipy.optimize.minimize(
                fun,
                y,
                jac=True,
                hess=hess,
                method="trust-exact",
                options={"gtol": 1e-12, "maxiter": _NEWTON_MAX_ITER},
            )
            iterations += int(res.nit)
            y = np.asarray(res.x, dtype=np.float64)
            if _newton_gap(y, e3, lam0, nrm, params) <= rtol:
                break
        else:
            converged = False
        if not np.isfinite(y).all():
            raise SolverError(
                "the force-closure optimiser diverged; check that E and the normals are finite "
                "and consistent"
            )

    lam = lam0 + e3 @ y
    sigma = _sigma(lam, nrm, *params[:3])[0]
    cost = float(_penalty(sigma, params[3])[0].sum())
    return ForceClosureResult(
        y=y,
        cost=cost,
        forces=lam.reshape(-1),
        sigma=sigma,
        force_closure=bool(np.all(sigma < -params[3])),
        iterations=iterations,
        converged=converged,
    )


def _newton_gap(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
) -> float:
    """Newton-decrement estimate of (cost - min) / cost at y."""
    c, g, hs = _cost_derivatives(y, e3, lam0, nrm, params, 2)
    if c <= 0.0:
        return 0.0
    step = np.linalg.lstsq(hs, g, rcond=None)[0]
    return float(max(g @ step, 0.0)) / (2.0 * c)


# --------------------------------------------------------------------------------------------
# The whole chain
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GraspAnalysis:
    """Result of :func:`analyse_grasp`. Arrays are read-only.

    Attributes
    ----------
    contacts : Contacts
    G : ndarray, (6, 3n)
        Grasp matrix.
    J : ndarray, (3n, nq)
        Hand Jacobian at the contacts.
    synergies : tuple of int
        Columns of the full synergy matrix used (0-based).
    maps : QuasistaticMaps
    E : ndarray, (3n, h)
        Controllable internal forces (orthonormal basis of ``range(P)``).
    rigid_body : RigidBodyMotions
        Synergy changes in ``null(P)`` and the rigid motions they produce.
    optimum : ForceClosureResult
        Minimum of the force-closure cost over ``y`` (forces ``-G_K w + E y``).
    """

    contacts: Contacts
    G: FloatArray
    J: FloatArray
    synergies: tuple[int, ...]
    maps: QuasistaticMaps
    E: FloatArray
    rigid_body: RigidBodyMotions
    optimum: ForceClosureResult

    def __post_init__(self) -> None:
        _freeze(self, ("G", "J", "E"))

    @property
    def force_closure(self) -> bool:
        """Whether the synergies can achieve force closure (all ``sigma < -k`` at the optimum)."""
        return self.optimum.force_closure

    @property
    def cost(self) -> float:
        """Minimum force-closure cost."""
        return self.optimum.cost


def analyse_grasp(
    J: ArrayLike,
    contacts: ArrayLike,
    center: ArrayLike | None,
    normals: ArrayLike | None,
    S: ArrayLike,
    synergies: Sequence[int] | None = None,
    *,
    Ks: ArrayLike | float = 1.0,
    Kq: ArrayLike | float = 1.0,
    Kz: ArrayLike | float = 1.0,
    mu: float = 0.8,
    fmin: float = 1.0,
    fmax: float = 30.0,
    k: float = 0.01,
    w: ArrayLike | None = None,
    rank_rtol: float = RANK_RTOL,
) -> GraspAnalysis:
    """Grasp analysis for a synergy subset: G, quasistatic maps, E, rigid motions, force closure.

    Parameters
    ----------
    J : array_like, shape (3n, nq)
        Hand Jacobian at the contacts (:func:`contact_jacobian` of ``Hand.kinematics``).
    contacts : array_like, shape (n, 3)
        Contact points, n >= 3 and not collinear.
    center, normals : array_like or None
        Object centre and inward normals; ``None`` for SynGrasp's defaults (mean of contacts,
        unit vectors towards it; see :func:`hard_finger_contacts`).
    S : array_like, shape (nq, nz_all)
        Synergy matrix.
    synergies : sequence of int, optional
        0-based columns of ``S`` to actuate (the paper's synergies {1, 2} are ``[0, 1]``);
        default all.
    Ks, Kq, Kz : float or array_like
        Stiffnesses (see :func:`quasistatic_maps`; ``Kz`` is for the chosen subset).
    mu, fmin, fmax, k : float
        Force-closure parameters (see :func:`force_closure_cost`).
    w : array_like, shape (6,), optional
        External wrench, balanced through ``G_K`` (the stiffness-weighted inverse, equal to the
        pseudo-inverse of ``G`` for isotropic ``Ks``).
    rank_rtol : float
        Rank tolerance for ``E`` and ``null(P)``.

    Returns
    -------
    GraspAnalysis
    """
    c = hard_finger_contacts(contacts, center, normals)
    g = grasp_matrix(c.points, c.center)
    j = _as_matrix(J, "contact Jacobian J", rows=3 * c.n)
    s_all = _as_array(S, "synergy matrix S", SynergyError)
    if s_all.ndim == 1:
        s_all = s_all.reshape(-1, 1)
    if s_all.ndim != 2:
        raise SynergyError(f"synergy matrix S must be 2-D (joints x synergies), got {s_all.shape}")
    cols = tuple(range(s_all.shape[1])) if synergies is None else tuple(int(i) for i in synergies)
    bad = [i for i in cols if not 0 <= i < s_all.shape[1]]
    if bad or not cols or len(set(cols)) != len(cols):
        raise SynergyError(
            f"synergy indices {list(cols)} must be distinct and within 0..{s_all.shape[1] - 1} "
            "(0-based columns of S)"
        )
    maps = quasistatic_maps(g, j, s_all[:, list(cols)], Ks, Kq, Kz)
    e = internal_force_basis(maps.P, rank_rtol, max_rank=3 * c.n - 6)
    rigid = rigid_body_motions(maps, rank_rtol)
    opt = optimise_internal_forces(
        e, c.normals, mu=mu, fmin=fmin, fmax=fmax, k=k, w=w, G_pinv=maps.G_K
    )
    return GraspAnalysis(c, g, j, cols, maps, e, rigid, opt)
