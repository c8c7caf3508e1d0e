"""Contact forces, their friction and force-bound constraints, and SynGrasp's force-closure
cost ``SGVcost`` (Bicchi 1995; Gabiccini, Bicchi, Prattichizzo, Malvezzi, Autonomous Robots 31,
2011), with the same penalty function.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import MappingError
from synergy_kin.grasp._checks import (
    FloatArray,
    as_array,
    as_matrix,
    friction_args,
    positive,
    unit_normals,
)

__all__ = [
    "contact_forces",
    "contact_constraints",
    "constraint_values",
    "penalty",
    "penalty_derivatives",
    "force_closure_cost",
]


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
    e = as_matrix(E, "internal-force basis E")
    yv = as_array(y, "internal-force coordinates y").reshape(-1)
    if yv.shape[0] != e.shape[1]:
        raise MappingError(
            f"y has {yv.shape[0]} entries but E has {e.shape[1]} columns; give one per column"
        )
    lam = e @ yv
    if w is not None:
        wv = as_array(w, "external wrench w").reshape(-1)
        if wv.shape != (6,):
            raise MappingError(f"external wrench w must have 6 entries, got {wv.shape[0]}")
        if G_pinv is None:
            if np.any(wv != 0.0):
                raise MappingError(
                    "an external wrench w needs the grasp matrix inverse; pass G_pinv = "
                    "grasp_pinv(G)"
                )
        else:
            gp = as_matrix(G_pinv, "G_pinv", rows=e.shape[0], cols=6)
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
    nrm = unit_normals(normals)
    lam = as_array(forces, "contact forces").reshape(-1, 3)
    if lam.shape != nrm.shape:
        raise MappingError(
            f"{lam.shape[0]} contact forces for {nrm.shape[0]} normals; give 3 force components "
            "per contact"
        )
    mu, fmin, fmax, _ = friction_args(mu, fmin, fmax, 1.0)
    return constraint_values(lam, nrm, mu, fmin, fmax)[0]


def constraint_values(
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
    s = as_array(sigma, "constraint values sigma")
    return penalty_derivatives(s, positive(k, "penalty margin k"))[0]


def penalty_derivatives(s: FloatArray, k: float) -> tuple[FloatArray, FloatArray, FloatArray]:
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
    nrm = unit_normals(normals)
    mu, fmin, fmax, k = friction_args(mu, fmin, fmax, k)
    lam = contact_forces(y, E, w, G_pinv).reshape(-1, 3)
    if lam.shape != nrm.shape:
        raise MappingError(
            f"E has {3 * lam.shape[0]} rows for {nrm.shape[0]} normals; give 3 rows per contact"
        )
    sigma = constraint_values(lam, nrm, mu, fmin, fmax)[0]
    return float(penalty_derivatives(sigma, k)[0].sum())
