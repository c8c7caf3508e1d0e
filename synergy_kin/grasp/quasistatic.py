"""Quasistatic maps of a compliant grasp actuated through synergies (``SGquasistaticMaps``).

The linear maps of Prattichizzo, Malvezzi, Bicchi (RSS 2010 / 2011) from a change of the synergy
references to object motion, contact forces, joint motion and torques, with SynGrasp's signs and
stiffness placement. See :mod:`synergy_kin.grasp` for the units of the stiffnesses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import MappingError, SynergyError
from synergy_kin.grasp._checks import (
    FloatArray,
    as_array,
    as_matrix,
    check_grasp_rank,
    freeze,
)
from synergy_kin.grasp.stiffness import stiffness_matrix

__all__ = ["QuasistaticMaps", "quasistatic_maps"]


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
        freeze(self, ("G_K", "Pq", "Vq", "Uq", "X", "Z", "Y", "V", "P", "Q", "T"))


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
        Default identity (SynGrasp's default, meaningful in its mm units; see the package notes on
        units, :mod:`synergy_kin.grasp`, for the SI equivalent).
    Kjq, Kju, Ksz : array_like, optional
        SynGrasp's geometric stiffness terms (nq x nq, nq x 6, nz x nz); neglected (zero) by
        default, as in SynGrasp when the hand structure has none.

    Returns
    -------
    QuasistaticMaps
    """
    g = as_matrix(G, "grasp matrix G", rows=6)
    nl = g.shape[1]
    j = as_matrix(J, "contact Jacobian J", rows=nl)
    nq = j.shape[1]
    s = as_array(S, "synergy matrix S", SynergyError)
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
    kjq = np.zeros((nq, nq)) if Kjq is None else as_matrix(Kjq, "Kjq", nq, nq)
    kju = np.zeros((nq, 6)) if Kju is None else as_matrix(Kju, "Kju", nq, 6)
    ksz = np.zeros((nz, nz)) if Ksz is None else as_matrix(Ksz, "Ksz", nz, nz)

    gkg = g @ ks @ g.T
    check_grasp_rank(gkg)
    gkg_inv = np.linalg.inv(gkg)
    g_k = ks @ g.T @ gkg_inv
    ksj = ks @ j
    pq = ksj - g_k @ (g @ ksj)
    vq = gkg_inv @ (g @ ksj)
    uq = j.T @ pq + kjq + kju @ vq
    try:
        # asarray only pins the dtype numpy's stubs leave open (float64 in, float64 out)
        x = np.asarray(np.linalg.solve(uq + kq, kq), np.float64)
        xs = x @ s
        z = s.T @ uq @ xs + ksz
        y = np.asarray(np.linalg.solve(z + kz, kz), np.float64)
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
