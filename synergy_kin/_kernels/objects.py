"""Compiled virtual objects: the A matrix (eq. 11) with its observable strains, and the object
rates.

:mod:`synergy_kin.objects.virtual_object` checks the inputs and wraps the buffers.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.layout import (
    AXES,
    CENTER,
    ROTATION,
    STRAIN,
    TRANSLATION,
    WEIGHTS,
)
from synergy_kin._kernels.linalg import cholesky_solve, gram_cols, rmatvec
from synergy_kin._kernels.samples import fingertips, readonly, rotation

__all__ = [
    "MIN_AXIS_RATIO",
    "object_matrix",
    "observable_strains",
    "ellipsoid_matrix",
    "normal_rates",
]

#: A strain whose column of A (the points' spread along its axis) is shorter than this fraction of
#: the longest strain column is not observable: it is dropped from A's pseudo-inverse, where it
#: would otherwise amplify the points' velocities by about 1/ratio.
MIN_AXIS_RATIO = 1e-2


@kernel
def object_matrix(
    points: np.ndarray, center: np.ndarray, axes: np.ndarray, ellipsoid: bool
) -> np.ndarray:
    """A (3n, 9) of the ellipsoid with unit ``axes`` (columns), or (3n, 7) of the sphere."""
    n = points.shape[0]
    A = np.zeros((3 * n, STRAIN + 3 if ellipsoid else STRAIN + 1))
    for i in range(n):
        x = points[i, 0] - center[0]
        y = points[i, 1] - center[1]
        z = points[i, 2] - center[2]
        r = 3 * i
        A[r, TRANSLATION] = A[r + 1, TRANSLATION + 1] = A[r + 2, TRANSLATION + 2] = 1.0
        # -skew(p - o) = [[0, z, -y], [-z, 0, x], [y, -x, 0]]
        A[r, ROTATION + 1], A[r, ROTATION + 2] = z, -y
        A[r + 1, ROTATION], A[r + 1, ROTATION + 2] = -z, x
        A[r + 2, ROTATION], A[r + 2, ROTATION + 1] = y, -x
        if ellipsoid:
            for j in range(3):
                c = x * axes[0, j] + y * axes[1, j] + z * axes[2, j]
                for k in range(3):
                    A[r + k, STRAIN + j] = axes[k, j] * c
        else:
            A[r, STRAIN], A[r + 1, STRAIN], A[r + 2, STRAIN] = x, y, z
    return A


@kernel
def observable_strains(A: np.ndarray) -> np.ndarray:
    """The ellipsoid strains the points can show: their spread along each axis (the norm of the
    strain's column of A) above :data:`MIN_AXIS_RATIO` times the largest spread (none if all
    points coincide)."""
    spread = np.zeros(3)
    for j in range(3):
        for r in range(A.shape[0]):
            spread[j] += A[r, STRAIN + j] * A[r, STRAIN + j]
    top = spread.max()
    # squared spreads, so the ratio is squared too
    return spread > (MIN_AXIS_RATIO * MIN_AXIS_RATIO) * top if top > 0.0 else spread > 1.0


@kernel
def ellipsoid_matrix(points, buf):
    """A of the ellipsoid in the fit buffer ``buf`` at ``points``, and its observable strains.

    A separate call from the fit (:mod:`synergy_kin._kernels.mvee`): fused into one kernel, the
    fit's code would be compiled a second time."""
    A = object_matrix(points, buf[CENTER : CENTER + 3], buf[AXES : AXES + 9].reshape(3, 3), True)
    return A, observable_strains(A)


@kernel
def normal_rates(A: np.ndarray, mask: np.ndarray, pdot: np.ndarray) -> tuple[np.ndarray, bool]:
    """``A^# ṗ`` over the observable columns (``mask``) by Cholesky on the column-scaled normal
    equations; ok flag (False when they are not positive definite or the result is not finite;
    the caller then takes the pseudo-inverse)."""
    cols = np.nonzero(mask)[0]
    k = cols.shape[0]
    out = np.zeros(A.shape[1])
    # Unit column scaling: translation columns are unitless, rotation and strain ones lengths;
    # scaling keeps the normal equations' conditioning that of the geometry, not of the units.
    rows = A.shape[0]
    scale = np.zeros(k)
    As = np.empty((rows, k))
    for j in range(k):
        acc = 0.0
        for i in range(rows):
            acc += A[i, cols[j]] * A[i, cols[j]]
        if not acc > 0.0:  # a zero column: singular, the pseudo-inverse handles it
            return out, False
        scale[j] = 1.0 / math.sqrt(acc)
        for i in range(rows):
            As[i, j] = A[i, cols[j]] * scale[j]
    y, ok = cholesky_solve(gram_cols(As), rmatvec(As, pdot))
    if not ok:
        return out, False
    for j in range(k):
        out[cols[j]] = y[j] * scale[j]
    return out, bool(np.all(np.isfinite(out)))


# -- the calls a run makes (synergy_kin._kernels.jit.calls): the virtual objects' fits
# (objects/virtual_object.py), in every run; points (n, 3) C-contiguous float64


@calls(ellipsoid_matrix)
def _ellipsoid_matrix_calls() -> Examples:
    """``fit_virtual_object("ellipsoid", ...)``: A at the points from the fit's buffer
    (:mod:`synergy_kin._kernels.layout`; writable, fresh from the fit)."""
    out = []
    for n in (3, 4, 5):
        buf = np.zeros(WEIGHTS + n)
        buf[CENTER : CENTER + 3] = 0.01
        buf[AXES : AXES + 9] = rotation(n).reshape(-1)
        out.append((fingertips(n, n), buf))
    return out


@calls(object_matrix)
def _object_matrix_calls() -> Examples:
    """``fit_virtual_object("sphere", ...)``: A of the sphere, its centre fresh from the fit, its
    axes the layout's read-only identity."""
    points = fingertips(5, 7)
    return [(points, points.mean(axis=0), readonly(np.eye(3)), False)]
