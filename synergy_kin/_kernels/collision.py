"""Compiled broad phase of the self-collision pairs: which pairs' bounding spheres come near."""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import kernel

__all__ = ["near_pairs"]


@kernel
def near_pairs(centres, radius, first, second, reach):
    """Indices of the pairs ``(first[k], second[k])`` whose bounding spheres (``centres`` (G, 3)
    [m], ``radius`` (G,)) are less than ``reach`` [m] from touching."""
    out = np.empty(first.shape[0], dtype=np.int64)
    n = 0
    for k in range(first.shape[0]):
        a, b = first[k], second[k]
        dx = centres[b, 0] - centres[a, 0]
        dy = centres[b, 1] - centres[a, 1]
        dz = centres[b, 2] - centres[a, 2]
        if math.sqrt(dx * dx + dy * dy + dz * dz) - radius[a] - radius[b] < reach:
            out[n] = k
            n += 1
    return out[:n]
