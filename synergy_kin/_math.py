"""Small numeric helpers shared by several stages of the flow (one definition each)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["PINV_RCOND", "pinv", "skew"]

#: Relative singular-value cut-off of every pseudo-inverse taken by synergy_kin (the robot's point
#: Jacobian, the A matrices): singular values below ``PINV_RCOND`` times the largest are zero.
PINV_RCOND = 1e-12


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
