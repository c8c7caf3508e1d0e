"""Small deterministic arrays for the kernels' declared calls
(:func:`synergy_kin._kernels.jit.calls`): what a hand's step passes, at a hand's sizes.

Only the types matter to what numba compiles (dtype, dimensions, C or Fortran order, read-only);
the values are a hand's, so that the calls run the paths a run takes (the test of the deferred
kernels compares both ways on them).
"""

from __future__ import annotations

import numpy as np

__all__ = ["generator", "readonly", "fortran", "fingertips", "rotation"]


def generator(seed: int = 0) -> np.random.Generator:
    """A seeded generator, one per declaration (each stands alone)."""
    return np.random.default_rng(seed)


def readonly(array: np.ndarray) -> np.ndarray:
    """``array``, read-only (as a virtual object's arrays and the layout's stand-ins are)."""
    array.setflags(write=False)
    return array


def fortran(array: np.ndarray) -> np.ndarray:
    """``array`` in Fortran order (as Pinocchio's ``data.J`` is)."""
    return np.asfortranarray(array)


def fingertips(n: int, seed: int = 0, flat: bool = False) -> np.ndarray:
    """n points (n, 3) [m] a hand's fingertips apart (about 5 cm), in one plane if ``flat``."""
    points = 0.05 * generator(seed).normal(size=(n, 3)) + np.array([0.02, -0.01, 0.1])
    if flat:
        points[:, 2] = 0.1
    return points


def rotation(seed: int = 0) -> np.ndarray:
    """A rotation matrix (3, 3), C-contiguous."""
    q, r = np.linalg.qr(generator(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0.0:
        q[:, 2] = -q[:, 2]
    return np.ascontiguousarray(q)
