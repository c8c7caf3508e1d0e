"""Named layouts of the flat buffers the compiled kernels read and write.

The kernels pass results through flat float arrays (one allocation per call, no tuples of arrays
to box). Every offset into such a buffer is named here, once, and used by the kernels and by the
Python code that wraps their results (numba folds these module constants into the machine code).

Ellipsoid fit buffer (``fit_buffer_size(n)`` floats, n the number of points)::

    [CENTER : CENTER + 3]        centre [m]
    [SEMI_AXES : SEMI_AXES + 3]  semi-axis lengths [m]
    [AXES : AXES + 9]            unit axes, row-major 3 x 3 (the axes are its columns)
    [WEIGHTS : WEIGHTS + n]      dual weights of the MVEE, on the simplex

Object parameter vector ``v = [ȯ, ω, ṡ]`` (eq. 9-11 of the paper) and the columns of A::

    [TRANSLATION : TRANSLATION + 3]  centre velocity [m/s]
    [ROTATION : ROTATION + 3]        angular velocity [rad/s]
    [STRAIN :]                       strain rates [1/s]: 1 for a sphere, 3 for an ellipsoid
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "CENTER",
    "SEMI_AXES",
    "AXES",
    "WEIGHTS",
    "fit_buffer_size",
    "TRANSLATION",
    "ROTATION",
    "STRAIN",
    "SPHERE_PARAMS",
    "ELLIPSOID_PARAMS",
    "IDENTITY_AXES",
    "NO_SEMI_AXES",
    "NO_WEIGHTS",
    "NO_SUPPORT",
]

CENTER = 0
SEMI_AXES = 3
AXES = 6
WEIGHTS = 15


def fit_buffer_size(n_points: int) -> int:
    """Length of the ellipsoid fit buffer for ``n_points`` points."""
    return WEIGHTS + n_points


TRANSLATION = 0
ROTATION = 3
STRAIN = 6
#: Number of motion parameters of a virtual sphere (one radial strain) and ellipsoid (three).
SPHERE_PARAMS = 7
ELLIPSOID_PARAMS = 9

# Stand-ins for "no previous fit" and for the sphere's axes. Read-only like a fit's own arrays, so
# that a kernel sees one array type whichever it gets and compiles once.
IDENTITY_AXES = np.eye(3)
NO_SEMI_AXES = np.ones(3)
NO_WEIGHTS = np.zeros(0)
NO_SUPPORT = np.zeros(0, dtype=np.int64)
for _arr in (IDENTITY_AXES, NO_SEMI_AXES, NO_WEIGHTS, NO_SUPPORT):
    _arr.flags.writeable = False
