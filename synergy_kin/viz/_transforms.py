"""4 x 4 transforms of the scene's nodes and the drawn size of a virtual object."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["rotation_of", "drawn_semi_axes", "transform_matrix", "translation_matrix"]


def rotation_of(axes: np.ndarray) -> np.ndarray:
    """The nearest proper rotation to a 3 x 3 matrix of (nearly) orthonormal columns."""
    u, _, vt = np.linalg.svd(np.asarray(axes, dtype=float))
    R = u @ vt
    if np.linalg.det(R) < 0:
        u[:, -1] *= -1.0
        R = u @ vt
    return R


def transform_matrix(R: np.ndarray, p: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """The 4 x 4 transform of rotation ``R`` and translation ``p`` [m], its columns scaled by
    ``scale`` (meshcat scales a node through its transform)."""
    T = np.eye(4)
    T[:3, :3] = R if scale is None else R * np.asarray(scale, dtype=float)[None, :]
    T[:3, 3] = p
    return T


def translation_matrix(p: Sequence[float] | np.ndarray) -> np.ndarray:
    """The 4 x 4 transform of a pure translation by ``p`` [m]."""
    return transform_matrix(np.eye(3), np.asarray(p, dtype=float))


def drawn_semi_axes(s: np.ndarray) -> np.ndarray:
    """Semi-axes drawn: at least 2 % of the largest and 0.5 mm, so a flat object stays visible."""
    s = np.abs(np.asarray(s, dtype=float))
    return np.maximum(s, max(0.02 * float(s.max(initial=0.0)), 5e-4))


def rotation_quaternions(R: np.ndarray) -> np.ndarray:
    """Unit quaternions (..., 4), three.js order ``x, y, z, w``, of rotations (..., 3, 3); along
    the first axis each keeps the sign nearer the one before (q and -q are one rotation, and a
    track that flips sign would make three.js's interpolation take the long way round)."""
    R = np.asarray(R, dtype=float)
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    # Shepperd: from the largest of w, x, y, z (the best conditioned), never a square root of a
    # negative number.
    cands = np.stack(
        [1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22],
        axis=-1,
    )
    pick = np.argmax(cands, axis=-1)
    s = 2.0 * np.sqrt(np.maximum(np.take_along_axis(cands, pick[..., None], -1)[..., 0], 1e-300))
    d10, d01 = R[..., 1, 0], R[..., 0, 1]
    d20, d02 = R[..., 2, 0], R[..., 0, 2]
    d21, d12 = R[..., 2, 1], R[..., 1, 2]
    by_w = np.stack([(d21 - d12) / s, (d02 - d20) / s, (d10 - d01) / s, s / 4], axis=-1)
    by_x = np.stack([s / 4, (d01 + d10) / s, (d02 + d20) / s, (d21 - d12) / s], axis=-1)
    by_y = np.stack([(d01 + d10) / s, s / 4, (d12 + d21) / s, (d02 - d20) / s], axis=-1)
    by_z = np.stack([(d02 + d20) / s, (d12 + d21) / s, s / 4, (d10 - d01) / s], axis=-1)
    q = np.choose(pick[..., None], [by_w, by_x, by_y, by_z])
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    if q.ndim >= 2 and len(q) > 1:
        flips = np.cumsum(np.sum(q[1:] * q[:-1], axis=-1) < 0, axis=0) % 2 == 1
        q[1:][flips] *= -1.0
    return q


def quaternion_rotations(q: np.ndarray) -> np.ndarray:
    """Rotations (..., 3, 3) of unit quaternions (..., 4) in three.js order ``x, y, z, w``."""
    x, y, z, w = np.moveaxis(np.asarray(q, dtype=float), -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )
