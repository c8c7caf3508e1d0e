"""4 x 4 transforms of the scene's nodes and the drawn size of a virtual object."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["_rotation_of", "_semi_axes", "_transform", "_translation"]


def _rotation_of(axes: np.ndarray) -> np.ndarray:
    """The nearest proper rotation to a 3 x 3 matrix of (nearly) orthonormal columns."""
    u, _, vt = np.linalg.svd(np.asarray(axes, dtype=float))
    R = u @ vt
    if np.linalg.det(R) < 0:
        u[:, -1] *= -1.0
        R = u @ vt
    return R


def _transform(R: np.ndarray, p: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """The 4 x 4 transform of rotation ``R`` and translation ``p`` [m], its columns scaled by
    ``scale`` (meshcat scales a node through its transform)."""
    T = np.eye(4)
    T[:3, :3] = R if scale is None else R * np.asarray(scale, dtype=float)[None, :]
    T[:3, 3] = p
    return T


def _translation(p: Sequence[float] | np.ndarray) -> np.ndarray:
    """The 4 x 4 transform of a pure translation by ``p`` [m]."""
    return _transform(np.eye(3), np.asarray(p, dtype=float))


def _semi_axes(s: np.ndarray) -> np.ndarray:
    """Semi-axes drawn: at least 2 % of the largest and 0.5 mm, so a flat object stays visible."""
    s = np.abs(np.asarray(s, dtype=float))
    return np.maximum(s, max(0.02 * float(s.max(initial=0.0)), 5e-4))
