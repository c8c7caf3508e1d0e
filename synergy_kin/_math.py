"""Small numeric helpers shared by several stages of the flow (one definition each)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["PINV_RCOND", "ROTATION_TOL", "clip", "pinv", "rotation", "skew"]

#: Relative singular-value cut-off of every pseudo-inverse taken by synergy_kin (the robot's point
#: Jacobian, the A matrices): singular values below ``PINV_RCOND`` times the largest are zero.
PINV_RCOND = 1e-12


#: How far from orthonormal a given rotation may be, ``max |R R^T - I|``: a rotation written with
#: 7 significant digits (float32, a config file, a printed matrix) is off by about 1e-7, and a
#: matrix not meant as a rotation by far more than 1e-6.
ROTATION_TOL = 1e-6


def clip(x: NDArray[np.float64], lower: ArrayLike, upper: ArrayLike) -> NDArray[np.float64]:
    """``np.clip(x, lower, upper)`` of float arrays (the same values, a new array) at a third of
    its cost: without its dispatch, which a loop pays several times a frame."""
    return np.minimum(np.maximum(x, lower), upper)


def rotation(matrix: ArrayLike) -> NDArray[np.float64] | None:
    """The rotation ``matrix`` is meant as, or None when it is none.

    A finite 3 x 3 matrix with det > 0 within :data:`ROTATION_TOL` of orthonormal is a rotation;
    one off by more than round-off is replaced by the nearest rotation (the polar factor, from the
    SVD), so that what follows computes with an exact one.
    """
    try:
        R = np.array(matrix, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    if R.shape != (3, 3) or not np.all(np.isfinite(R)) or np.linalg.det(R) <= 0:
        return None
    off = float(np.abs(R @ R.T - np.eye(3)).max())
    if off > ROTATION_TOL:
        return None
    if off > 1e-12:
        U, _, Vt = np.linalg.svd(R)
        R = U @ Vt
    return R


def pinv(a: ArrayLike) -> NDArray[np.float64]:
    """Moore-Penrose pseudo-inverse with the project's cut-off :data:`PINV_RCOND`."""
    return np.linalg.pinv(np.asarray(a, dtype=np.float64), rcond=PINV_RCOND)


def skew(v: ArrayLike) -> NDArray[np.float64]:
    """Cross-product matrix: ``skew(v) @ x == np.cross(v, x)``.

    Parameters
    ----------
    v : array_like, shape (3,)

    Returns
    -------
    ndarray, shape (3, 3)
        ``[[0, -v3, v2], [v3, 0, -v1], [-v2, v1, 0]]`` (SynGrasp's ``SGskew``).
    """
    x, y, z = np.asarray(v, dtype=np.float64).reshape(3)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
