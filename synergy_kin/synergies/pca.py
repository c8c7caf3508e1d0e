"""Principal component analysis of hand postures: the math behind a learnt synergy basis.

:meth:`SynergyBasis.from_postures <synergy_kin.synergies.SynergyBasis.from_postures>` builds the
basis from :func:`principal_components`; this module knows nothing of the class.

Sign convention of learnt bases: synergy 1 has a positive sum of entries (so for hands whose
flexion is positive, as all built-in hands, it closes the hand when flexion dominates it); every
other synergy has its largest-magnitude entry positive.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from synergy_kin.errors import SynergyError

__all__ = ["principal_components"]


def principal_components(
    postures: Any, n_components: int | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Principal directions, mean and variances of ``postures``.

    Parameters
    ----------
    postures
        One posture per row (``m x nq``) [rad].
    n_components
        How many components to keep; default: every component of non-zero variance. At most
        ``min(m - 1, nq)``.

    Returns
    -------
    directions : ndarray
        ``nq x k``, orthonormal columns by decreasing variance, signed by the module's convention
        [rad per unit synergy].
    mean : ndarray
        The mean posture, ``nq`` [rad].
    variance : ndarray
        The (sample, ``m - 1``) variance of the postures along each direction, ``k`` [rad^2].
    ratio : ndarray
        That variance as a fraction of the postures' total variance (all components), ``k``.
    """
    try:
        q = np.asarray(postures, dtype=float)
    except (TypeError, ValueError):
        raise SynergyError("postures are not numeric; give one posture (angles) per row") from None
    if q.ndim != 2 or q.shape[1] == 0:
        raise SynergyError(
            f"postures have shape {q.shape}; give a 2-D array, one posture per row and one "
            "column per joint"
        )
    if not np.all(np.isfinite(q)):
        r, c = np.argwhere(~np.isfinite(q))[0]
        raise SynergyError(
            f"postures contain NaN or inf (posture {r + 1}, joint {c + 1}); fix or drop them"
        )
    m, nq = q.shape
    # centring costs one degree of freedom: m postures span at most m - 1 directions
    limit = min(m - 1, nq)
    if n_components is not None:
        if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)):
            raise SynergyError(f"n_components {n_components!r} is not an integer; give 1 .. {nq}")
        if n_components < 1 or n_components > nq:
            raise SynergyError(
                f"cannot learn {n_components} synergies for {nq} joints; give 1 .. {nq}"
            )
        if n_components > m - 1:
            raise SynergyError(
                f"fewer postures ({m}) than needed for {n_components} synergies; give at least "
                f"{n_components + 1} postures or ask for fewer components"
            )
    elif m < 2:
        raise SynergyError(f"PCA needs at least 2 postures, got {m}; give more postures")
    mean = q.mean(axis=0)
    _, sv, vt = np.linalg.svd(q - mean, full_matrices=False)
    total = float(np.sum(sv**2))
    if total <= 0.0 or sv[0] <= 1e-12 * math.sqrt(nq):
        raise SynergyError("all postures are the same; PCA needs postures that differ")
    # numerical rank, with numpy's matrix_rank tolerance
    rank = int(np.sum(sv > sv[0] * max(m, nq) * np.finfo(float).eps))
    k = min(rank, limit) if n_components is None else int(n_components)
    comps = vt[:k].T.copy()
    for j in range(k):
        c = comps[:, j]
        s = float(c.sum())
        # a first synergy summing to (almost) zero has no closing direction: sign it as the others
        if j > 0 or abs(s) <= 1e-9 * np.abs(c).sum():
            s = float(c[np.argmax(np.abs(c))])
        if s < 0:
            comps[:, j] = -c
    var = sv[:k] ** 2 / (m - 1)
    return comps, mean, var, sv[:k] ** 2 / total
