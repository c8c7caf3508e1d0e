"""The minimum enclosing sphere of a point set (exact, warm-startable along a motion).

Its radius ratio between the two hands gives the mapping's scaling factor ``k_sc = r_r / r_h``.
The numeric work is compiled (:mod:`synergy_kin._kernels.sphere`: Welzl with move-to-front and
pivoting); this module validates input and wraps results. Lengths in metres.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin._kernels import sphere as kernel
from synergy_kin._kernels.layout import NO_SUPPORT
from synergy_kin.errors import GeometryError
from synergy_kin.objects._checks import as_points

__all__ = ["min_enclosing_sphere", "min_enclosing_sphere_warm", "sphere_unchecked", "support_hint"]

FloatArray = NDArray[np.float64]


def min_enclosing_sphere(points: ArrayLike) -> tuple[FloatArray, float]:
    """Exact minimum enclosing sphere of a point set.

    Welzl's algorithm with move-to-front and Gaertner's pivoting, run on the points in their given
    order (deterministic; the sphere itself is unique, so any order gives the same result up to
    rounding). Supports of 2, 3 and 4 points use closed-form circumcentres; collinear or coplanar
    supports, which only rounding can produce, fall back to the support's own minimum ball.
    Coincident, collinear and coplanar inputs are all handled. Compiled
    (:mod:`synergy_kin._kernels.sphere`). :func:`min_enclosing_sphere_warm` returns the same sphere
    and its support, and accepts the previous step's support as a warm start.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points in metres, n >= 1.

    Returns
    -------
    centre : ndarray, shape (3,)
        Sphere centre (metres).
    radius : float
        Sphere radius (metres), the largest distance from ``centre`` to a point, so every point
        is inside by construction; 0 for a single point.

    Raises
    ------
    GeometryError
        If ``points`` is not an (n, 3) array with n >= 1 or holds non-finite values.
    """
    centre, radius, _ = sphere_unchecked(as_points(points))
    return centre, radius


def min_enclosing_sphere_warm(
    points: ArrayLike, previous_support: Sequence[int] | None = None
) -> tuple[FloatArray, float, tuple[int, ...]]:
    """:func:`min_enclosing_sphere`, warm started from the support of the previous step.

    Along a motion the support (the 1-4 points on the sphere that decide it) rarely changes. The
    ball through the previous support points is accepted only if it is exactly optimal: the points
    are affinely independent, the centre lies in their convex hull, and every point is inside
    (to Welzl's own boundary slack), the optimality conditions of the minimum ball. Otherwise, or
    when the indices no longer fit the points, the answer comes from Welzl's algorithm as in
    :func:`min_enclosing_sphere`. Either way the ball is computed from its support in index order,
    so the warm and the cold answer are the same bits whenever they find the same support, as
    they do for points in general position.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points in metres, n >= 1.
    previous_support : sequence of int, optional
        Indices into ``points``, typically the ``support`` returned by the previous call. Ignored
        unless they are 1-4 distinct indices in ``range(n)``.

    Returns
    -------
    centre : ndarray, shape (3,)
        Sphere centre (metres).
    radius : float
        Sphere radius (metres), the largest distance from ``centre`` to a point.
    support : tuple of int
        Sorted indices of the points the sphere was built from (on its boundary).

    Raises
    ------
    GeometryError
        If ``points`` is not an (n, 3) finite array with n >= 1, or ``previous_support`` is not
        a sequence of integers.
    """
    arr = as_points(points)
    hint = None
    if previous_support is not None:
        try:
            indices = sorted(map(operator.index, previous_support))
        except TypeError:
            raise GeometryError(
                f"previous_support must be a sequence of point indices or None, got "
                f"{previous_support!r}; pass the support returned by the last call"
            ) from None
        n = arr.shape[0]
        if (
            1 <= len(indices) <= 4
            and indices[0] >= 0
            and indices[-1] < n
            and all(a < b for a, b in zip(indices, indices[1:], strict=False))
        ):
            hint = tuple(indices)
    return sphere_unchecked(arr, hint)


def sphere_unchecked(
    points: FloatArray, previous_support: tuple[int, ...] | None = None
) -> tuple[FloatArray, float, tuple[int, ...]]:
    """:func:`min_enclosing_sphere_warm` without input validation, for a control loop that
    already holds a finite float (n, 3) array and the support the previous call returned (a hint
    that does not fit the points is ignored, as there)."""
    centre, radius, support, _ = kernel.enclosing_ball(
        points, support_hint(previous_support, len(points))
    )
    return centre, float(radius), tuple(support.tolist())


def support_hint(previous_support: tuple[int, ...] | None, n: int) -> np.ndarray:
    """The kernel's warm-start support: the previous one if it fits n points, else none."""
    if previous_support and len(previous_support) <= 4 and previous_support[-1] < n:
        hint = np.array(previous_support, dtype=np.int64)
        hint.setflags(write=False)  # as NO_SUPPORT: one kernel compilation for both
        return hint
    return NO_SUPPORT
