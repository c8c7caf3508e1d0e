"""Enclosing spheres and ellipsoids of small point sets (the hand's reference points).

The object-based mapping of Gioioso et al. describes the hand by two virtual objects computed from
a few reference points (typically 3-5 fingertips, 0.02-0.2 m apart):

* the minimum enclosing sphere, whose radius ratio gives the scaling factor ``k_sc = r_r / r_h``;
* the minimum-volume enclosing ellipsoid (MVEE), whose centre, axes and semi-axes are tracked.

Both run at every step of a control loop, on 3-20 points, where an interpreted version pays more
for its per-operation overhead than for the arithmetic: this module validates input and wraps
results, the numeric work is compiled with numba in :mod:`synergy_kin._kernels.sphere` (an exact
Welzl with move-to-front and pivoting, optionally warm started from the previous step's support,
:func:`min_enclosing_sphere_warm`) and :mod:`synergy_kin._kernels.mvee` (the ellipsoid on the dual
log-det problem: in closed form for n = d + 1 points, from one scalar equation for n = d + 2,
otherwise by an active-set Newton method with warm starts; axes kept continuous along a motion).

All lengths are in metres (any consistent unit works; nothing here is unit-specific except the
documented absolute constants).
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from synergy_kin._kernels import mvee as mvee_kernel
from synergy_kin._kernels import sphere as sphere_kernel
from synergy_kin.errors import GeometryError

__all__ = [
    "RANK_TOL",
    "THICKNESS_FRACTION",
    "DEGENERATE_RADIUS",
    "MAX_ITERATIONS",
    "EllipsoidFit",
    "affine_hull",
    "min_enclosing_sphere",
    "min_enclosing_sphere_warm",
    "sphere_unchecked",
    "fit_unchecked",
    "enclosing_unchecked",
    "mvee",
    "ellipsoid_contains",
]

RANK_TOL: float = 1e-9
"""Relative singular-value threshold of :func:`affine_hull`.

A direction of the centred point cloud counts as part of the affine hull when its singular value
exceeds ``RANK_TOL`` times the largest one. Rounding of the coordinates is ~eps = 2.2e-16 of the
hand's size, so at 1e-9 a thin direction (0.1 nm across a 0.1 m hand) is still resolved to about
eps / RANK_TOL = 2e-7 relative, better than the default MVEE tolerance: such a set is genuinely
3-D and is fitted in 3-D, as a thin ellipsoid. Anything flatter (e.g. 4 points 1e-12 m off a
plane) is indistinguishable from rounding noise and is fitted as flat, with a
:data:`THICKNESS_FRACTION` thickness. The switch is discontinuous by nature; 1e-9 puts it where
no physical hand configuration lives.
"""

THICKNESS_FRACTION: float = 0.1
"""Semi-axis given to each direction missing from the affine hull, as a fraction of the smallest
fitted semi-axis. 0.1 keeps a flat set visibly flat while bounding the condition number of the
shape matrix by 100, so downstream inverses and volume ratios stay finite."""

DEGENERATE_RADIUS: float = 1e-6
"""Semi-axis length (metres) of the sphere returned by :func:`mvee` when all points coincide
(rank 0): small against any hand, positive so the shape matrix stays invertible."""

MAX_ITERATIONS: int = 100
"""Iteration cap of the MVEE solver; typical fits need 0-10 (it is a safety net, not a budget)."""


FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------------------------
# Input validation
# --------------------------------------------------------------------------------------------


def _as_points(points: ArrayLike) -> FloatArray:
    """``points`` as a finite, contiguous float64 array of shape (n, 3), n >= 1, or raise."""
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise GeometryError(
            f"points cannot be read as a float array ({exc}); pass an (n, 3) array of xyz "
            "positions in metres"
        ) from None
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
        raise GeometryError(
            f"points must have shape (n, 3) with n >= 1, got shape {arr.shape}; pass one xyz row "
            "per point"
        )
    if not np.isfinite(arr).all():
        raise GeometryError(
            "points contain NaN or infinite values; remove or repair the non-finite rows first"
        )
    return np.ascontiguousarray(arr)  # the kernels are compiled for contiguous arrays


def _positive_float(value: float, name: str, upper: float = math.inf) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (0.0 < x <= upper):
        bound = "" if math.isinf(upper) else f" and <= {upper:g}"
        raise GeometryError(f"{name} must be a finite number > 0{bound}, got {value!r}; fix it")
    return x


# --------------------------------------------------------------------------------------------
# Affine hull
# --------------------------------------------------------------------------------------------


def affine_hull(
    points: ArrayLike, rank_tol: float = RANK_TOL
) -> tuple[FloatArray, FloatArray, int]:
    """Affine hull of a point set, from the SVD of the centred points.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points in metres, n >= 1.
    rank_tol : float
        Relative singular-value threshold (see :data:`RANK_TOL`), in (0, 1]. Singular values
        below ``100 * eps * (|centroid| + sigma_max) * sqrt(n)`` are always dropped: at that size
        they are rounding noise of the coordinates.

    Returns
    -------
    centroid : ndarray, shape (3,)
        Mean of the points (metres); the hull passes through it.
    basis : ndarray, shape (3, rank)
        Orthonormal columns spanning the hull directions, most spread direction first.
    rank : int
        Dimension of the hull, 0 (all points coincide) to 3.
    """
    arr = _as_points(points)
    rank_tol = _positive_float(rank_tol, "rank_tol", upper=1.0)
    centroid, _, _, vt, rank = mvee_kernel.hull(arr, rank_tol)
    return centroid, vt[:rank].T.copy(), int(rank)


# --------------------------------------------------------------------------------------------
# Minimum enclosing sphere (Welzl, move-to-front: synergy_kin._kernels.sphere)
# --------------------------------------------------------------------------------------------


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
    centre, radius, _ = sphere_unchecked(_as_points(points))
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
    arr = _as_points(points)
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
    centre, radius, support, _ = sphere_kernel.meb(points, _hint(previous_support, len(points)))
    return centre, float(radius), tuple(support.tolist())


_NO_HINT = np.zeros(0, dtype=np.int64)


def _hint(previous_support: tuple[int, ...] | None, n: int) -> np.ndarray:
    """The kernel's warm-start support: the previous one if it fits n points, else none."""
    if previous_support and len(previous_support) <= 4 and previous_support[-1] < n:
        return np.array(previous_support, dtype=np.int64)
    return _NO_HINT


# --------------------------------------------------------------------------------------------
# Minimum-volume enclosing ellipsoid
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class EllipsoidFit:
    """An enclosing ellipsoid ``{x : (x - center)^T M (x - center) <= 1}``.

    ``M = axes @ diag(semi_axes**-2) @ axes.T`` (see :attr:`shape_matrix`). Arrays are read-only.

    Attributes
    ----------
    center : ndarray, shape (3,)
        Centre (metres).
    semi_axes : ndarray, shape (3,)
        Semi-axis lengths (metres), all > 0. Sorted descending, except when the fit was made with
        ``previous``: then entry i belongs to ``axes[:, i]`` in the order matched to the previous
        fit (continuity along a motion beats sorting).
    axes : ndarray, shape (3, 3)
        Unit axes as columns, a right-handed rotation (det = +1); ``axes[:, i]`` has length
        ``semi_axes[i]``.
    rank : int
        Dimension of the affine hull actually fitted (0-3); the ``3 - rank`` missing axes carry
        ``thickness_fraction`` times the smallest fitted semi-axis (``DEGENERATE_RADIUS`` if 0).
    iterations : int
        Solver iterations (0 when the start was already optimal, e.g. n = rank + 1 or, solved
        directly, n = rank + 2).
    weights : ndarray, shape (n,)
        Dual weights on the simplex (non-zero on the points that touch the fitted ellipsoid);
        reused to warm start the next fit.
    gap : float
        Achieved tolerance ``max_i g_i / rank - 1`` (see :func:`mvee`), <= tol when converged.
    converged : bool
        Whether ``gap <= tol`` was reached within :data:`MAX_ITERATIONS`. The ellipsoid encloses
        the points either way.
    """

    center: FloatArray
    semi_axes: FloatArray
    axes: FloatArray
    rank: int
    iterations: int
    weights: FloatArray
    gap: float
    converged: bool

    def __post_init__(self) -> None:
        for name in ("center", "semi_axes", "axes", "weights"):
            arr = np.array(getattr(self, name), dtype=np.float64)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)

    @classmethod
    def _fresh(
        cls, buf: FloatArray, rank: int, iterations: int, gap: float, converged: bool
    ) -> EllipsoidFit:
        """Build from the kernel's output ``buf`` (centre, semi-axes, axes row-major, weights)
        without the defensive copies of the public constructor: the four arrays are read-only
        views of ``buf``."""
        buf.flags.writeable = False
        fit = object.__new__(cls)
        attrs = fit.__dict__
        attrs["center"] = buf[0:3]
        attrs["semi_axes"] = buf[3:6]
        attrs["axes"] = buf[6:15].reshape(3, 3)
        attrs["rank"] = int(rank)
        attrs["iterations"] = int(iterations)
        attrs["weights"] = buf[15:]
        attrs["gap"] = float(gap)
        attrs["converged"] = bool(converged)
        return fit

    @property
    def shape_matrix(self) -> FloatArray:
        """M (3 x 3, 1/metres^2) with the ellipsoid ``(x - c)^T M (x - c) <= 1``."""
        return (self.axes / self.semi_axes**2) @ self.axes.T

    @property
    def volume(self) -> float:
        """Volume (metres^3) of the full, thickness-completed ellipsoid."""
        return 4.0 / 3.0 * math.pi * float(np.prod(self.semi_axes))


def ellipsoid_contains(fit: EllipsoidFit, points: ArrayLike) -> FloatArray:
    """Squared Mahalanobis distance ``(p - c)^T M (p - c)`` of each point to ``fit``.

    Uses the full-rank (thickness-completed) ellipsoid; values <= 1 are inside.

    Parameters
    ----------
    fit : EllipsoidFit
        The ellipsoid.
    points : array_like, shape (n, 3)
        Points in metres.

    Returns
    -------
    ndarray, shape (n,)
        Dimensionless squared distances.
    """
    pts = _as_points(points)
    # Elementwise, in a fixed order (no BLAS kernel with its own summation order or fused
    # multiply-adds): the compiled mvee evaluates exactly these operations when it enlarges a
    # fit to contain its points, so the guarantee holds to the last bit.
    d = pts - fit.center
    dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
    (a0, b0, c0), (a1, b1, c1), (a2, b2, c2) = fit.axes.tolist()
    s0, s1, s2 = fit.semi_axes.tolist()
    la = (dx * a0 + dy * a1 + dz * a2) / s0
    lb = (dx * b0 + dy * b1 + dz * b2) / s1
    lc = (dx * c0 + dy * c1 + dz * c2) / s2
    return la * la + lb * lb + lc * lc


def mvee(
    points: ArrayLike,
    tol: float = 1e-6,
    previous: EllipsoidFit | None = None,
    thickness_fraction: float = THICKNESS_FRACTION,
) -> EllipsoidFit:
    """Minimum-volume enclosing ellipsoid of a point set, robust to degenerate sets.

    The points are reduced to their affine hull (:func:`affine_hull` with :data:`RANK_TOL`),
    of dimension d = rank, and whitened there (an affine map, under which the MVEE is
    equivariant, so thin sets stay well conditioned). The dual problem
    ``max log det sum_i u_i [z_i; 1][z_i; 1]^T`` over weights u on the simplex is solved by an
    active-set Newton method: a handful of iterations, 0 when the start is already optimal:
    n = d + 1 (uniform weights are exact: the closed form, centre = centroid and shape from the
    covariance), n = d + 2 (the optimal weights follow from the points' affine dependency and one
    scalar equation, see :func:`synergy_kin._kernels.mvee.direct_weights`) or d = 1 (the two
    extreme points).

    Tolerance: with c = sum u_i z_i, S = sum u_i (z_i - c)(z_i - c)^T and g_i =
    (z_i - c)^T S^-1 (z_i - c), the solver stops when ``max g <= (1 + tol) d`` (the optimum has
    max g = d). The returned ellipsoid is ``{(z - c)^T S^-1 (z - c) <= max g}``, so it contains
    every point and its d-dimensional volume is at most ``(1 + tol)^(d / 2)`` times the minimum
    (a duality bound). ``gap`` reports ``max g / d - 1``. Mapped back to metres, it is enlarged by
    the rounding of that map if needed (relative eps * sigma_max / sigma_min, at most ~2e-7 for
    the thinnest hull :data:`RANK_TOL` admits), so that ``ellipsoid_contains(fit, points) <= 1``
    holds exactly, as evaluated in floating point.

    The 3 - d directions missing from the hull get semi-axes ``thickness_fraction`` times the
    smallest fitted semi-axis and complete the fitted axes to a right-handed frame; when all points
    coincide (d = 0) the result is a sphere of radius :data:`DEGENERATE_RADIUS` at the point.

    Speed: the numeric work is compiled (:mod:`synergy_kin._kernels.mvee`); a warm-started fit of
    a hand's 4-5 fingertips costs a few microseconds, most of it two one-sided Jacobi SVDs.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points in metres, n >= 1.
    tol : float
        Relative tolerance on the optimality measure above, > 0.
    previous : EllipsoidFit, optional
        Fit of the previous time step along a motion. Its weights warm start the solver (when it
        has the same number of points and rank; for n = d + 2 they only seed the scalar
        equation, n = d + 1 needs no start), and the returned axes are matched to it: each new
        axis takes the slot of the previous axis it is most aligned with (best of the 6
        permutations) and its sign makes ``dot(axes[:, i], previous.axes[:, i]) > 0``, keeping
        det = +1. ``semi_axes`` then follow that order and are not necessarily sorted.
    thickness_fraction : float
        In (0, 1]; see :data:`THICKNESS_FRACTION`.

    Returns
    -------
    EllipsoidFit
        Centre, semi-axes (metres), axes, rank, iterations, weights, gap and convergence flag.

    Raises
    ------
    GeometryError
        If ``points`` is not an (n, 3) finite array with n >= 1, or ``tol`` or
        ``thickness_fraction`` is out of range, or ``previous`` is not an EllipsoidFit.
    """
    arr = _as_points(points)
    tol = _positive_float(tol, "tol")
    thickness_fraction = _positive_float(thickness_fraction, "thickness_fraction", upper=1.0)
    if previous is not None and not isinstance(previous, EllipsoidFit):
        raise GeometryError(
            f"previous must be an EllipsoidFit or None, got {type(previous).__name__}; pass the "
            "result of the last mvee call"
        )
    if previous is not None and (
        previous.axes.shape != (3, 3)
        or previous.semi_axes.shape != (3,)
        or previous.weights.ndim != 1
    ):
        raise GeometryError(
            f"previous has axes {previous.axes.shape}, semi-axes {previous.semi_axes.shape} and "
            f"weights {previous.weights.shape}; pass an EllipsoidFit of 3-D points"
        )
    return fit_unchecked(arr, tol, previous, thickness_fraction)


# Stand-ins for "no previous fit" (read-only like a fit's arrays, so the kernel compiles once).
_NO_AXES = np.eye(3)
_NO_SEMI = np.ones(3)
_NO_WEIGHTS = np.zeros(0)
for _arr in (_NO_AXES, _NO_SEMI, _NO_WEIGHTS):
    _arr.flags.writeable = False


def fit_unchecked(
    points: FloatArray,
    tol: float = 1e-6,
    previous: EllipsoidFit | None = None,
    thickness_fraction: float = THICKNESS_FRACTION,
) -> EllipsoidFit:
    """:func:`mvee` without input validation, for a control loop that already holds a finite
    C-contiguous float64 (n, 3) array and valid options."""
    buf = np.empty(15 + points.shape[0])
    rank, iterations, gap, converged = mvee_kernel.fit(
        points, tol, RANK_TOL, thickness_fraction, DEGENERATE_RADIUS, MAX_ITERATIONS,
        *_previous_arrays(previous), buf,
    )  # fmt: skip
    return EllipsoidFit._fresh(buf, rank, iterations, gap, converged)


def enclosing_unchecked(
    points: FloatArray,
    tol: float,
    previous: EllipsoidFit | None,
    previous_support: tuple[int, ...] | None,
) -> tuple[EllipsoidFit, float, tuple[int, ...]]:
    """The MVEE (:func:`fit_unchecked`) and the minimum enclosing sphere's radius and support
    (:func:`sphere_unchecked`) of the same points, in one compiled call: what a virtual
    ellipsoid needs at every step of a motion."""
    buf = np.empty(15 + points.shape[0])
    rank, iterations, gap, converged, radius, support = _enclosing(
        points, tol, RANK_TOL, THICKNESS_FRACTION, DEGENERATE_RADIUS, MAX_ITERATIONS,
        *_previous_arrays(previous), _hint(previous_support, points.shape[0]), buf,
    )  # fmt: skip
    fit = EllipsoidFit._fresh(buf, rank, iterations, gap, converged)
    return fit, radius, tuple(support.tolist())


def _previous_arrays(
    previous: EllipsoidFit | None,
) -> tuple[FloatArray, FloatArray, FloatArray, int, bool]:
    """The kernel's view of the previous fit: axes, semi-axes, weights, rank, whether given."""
    if previous is None:
        return _NO_AXES, _NO_SEMI, _NO_WEIGHTS, -1, False
    return previous.axes, previous.semi_axes, previous.weights, previous.rank, True


@njit(cache=True)
def _enclosing(
    points, tol, rank_tol, thickness, degenerate, max_iter,
    prev_axes, prev_semi, prev_weights, prev_rank, has_prev, hint, buf,
):  # fmt: skip
    """:func:`mvee_kernel.fit` and :func:`sphere_kernel.meb` of the same points, one call."""
    rank, iterations, gap, converged = mvee_kernel.fit(
        points, tol, rank_tol, thickness, degenerate, max_iter,
        prev_axes, prev_semi, prev_weights, prev_rank, has_prev, buf,
    )  # fmt: skip
    _, radius, support, _ = sphere_kernel.meb(points, hint)
    return rank, iterations, gap, converged, radius, support
