"""The minimum-volume enclosing ellipsoid (MVEE) of a point set, robust to degenerate sets.

The virtual ellipsoid of the mapping (its centre, axes and semi-axes are what the paper tracks).
The numeric work is compiled (:mod:`synergy_kin._kernels.mvee`: the dual log-det problem, in
closed form for n = d + 1 points, from one scalar equation for n = d + 2, otherwise by an
active-set Newton method with warm starts; axes kept continuous along a motion); this module
validates input and wraps results. Lengths in metres (any consistent unit works; nothing here is
unit-specific except the documented absolute constants).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin._kernels import layout
from synergy_kin._kernels import mvee as kernel
from synergy_kin.errors import GeometryError
from synergy_kin.objects._checks import as_points, positive_float

__all__ = [
    "RANK_TOL",
    "THICKNESS_FRACTION",
    "DEGENERATE_RADIUS",
    "MAX_ITERATIONS",
    "EllipsoidFit",
    "affine_hull",
    "mvee",
    "fit_unchecked",
    "ellipsoid_contains",
    "previous_fit_buffer",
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
    arr = as_points(points)
    rank_tol = positive_float(rank_tol, "rank_tol", upper=1.0)
    centroid, _, _, vt, rank = kernel.hull(arr, rank_tol)
    return centroid, vt[:rank].T.copy(), int(rank)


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
        """Build from the kernel's fit buffer (:mod:`synergy_kin._kernels.layout`) without the
        defensive copies of the public constructor: the four arrays are read-only views of
        ``buf``."""
        buf.setflags(write=False)
        fit = object.__new__(cls)
        attrs = fit.__dict__
        attrs["center"] = buf[layout.CENTER : layout.CENTER + 3]
        attrs["semi_axes"] = buf[layout.SEMI_AXES : layout.SEMI_AXES + 3]
        attrs["axes"] = buf[layout.AXES : layout.AXES + 9].reshape(3, 3)
        attrs["rank"] = int(rank)
        attrs["iterations"] = int(iterations)
        attrs["weights"] = buf[layout.WEIGHTS :]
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
    pts = as_points(points)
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
    arr = as_points(points)
    tol = positive_float(tol, "tol")
    thickness_fraction = positive_float(thickness_fraction, "thickness_fraction", upper=1.0)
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


def fit_unchecked(
    points: FloatArray,
    tol: float = 1e-6,
    previous: EllipsoidFit | None = None,
    thickness_fraction: float = THICKNESS_FRACTION,
) -> EllipsoidFit:
    """:func:`mvee` without input validation, for a control loop that already holds a finite
    C-contiguous float64 (n, 3) array and valid options."""
    buf = np.empty(layout.fit_buffer_size(points.shape[0]))
    prev = previous_fit_buffer(previous)
    rank, iterations, gap, converged, solved = kernel.fit_direct(
        points, tol, RANK_TOL, thickness_fraction, *prev, buf
    )
    if not solved:  # no closed form: iterate (the solver is compiled on first need)
        rank, iterations, gap, converged = kernel.fit(
            points, tol, RANK_TOL, thickness_fraction, DEGENERATE_RADIUS, MAX_ITERATIONS,
            *prev, buf,
        )  # fmt: skip
    return EllipsoidFit._fresh(buf, rank, iterations, gap, converged)


_NO_PREVIOUS = np.zeros(layout.fit_buffer_size(0))
_NO_PREVIOUS.flags.writeable = False


def previous_fit_buffer(previous: EllipsoidFit | None) -> tuple[FloatArray, int, bool]:
    """The kernels' view of a previous fit: its fit buffer (:mod:`synergy_kin._kernels.layout`),
    its rank, and whether there is one."""
    if previous is None:
        return _NO_PREVIOUS, -1, False
    buf = np.concatenate(
        [previous.center, previous.semi_axes, previous.axes.reshape(-1), previous.weights]
    )
    buf.setflags(write=False)  # as a fit's own buffer: one kernel compilation
    return buf, previous.rank, True
