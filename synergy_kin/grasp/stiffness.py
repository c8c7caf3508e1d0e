"""Stiffness matrices (contact, joint, synergy) from a scalar, a diagonal or an SPD matrix."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import MappingError
from synergy_kin.grasp._checks import FloatArray, as_array

__all__ = ["stiffness_matrix"]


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
    arr = as_array(value, name)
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
