"""Enclosing spheres and ellipsoids of small point sets (the hand's reference points).

The object-based mapping of Gioioso et al. describes the hand by two virtual objects computed from
a few reference points (typically 3-5 fingertips, 0.02-0.2 m apart):

* the minimum enclosing sphere, whose radius ratio gives the scaling factor ``k_sc = r_r / r_h``;
* the minimum-volume enclosing ellipsoid (MVEE), whose centre, axes and semi-axes are tracked.

Both run at every step of a control loop, so they are written for 3-20 points, where numpy's
per-call cost exceeds the arithmetic: the sphere is an exact Welzl (move-to-front, pivoting) in
plain Python floats, optionally warm started from the previous step's support
(:func:`min_enclosing_sphere_warm`). The ellipsoid is solved on the dual log-det problem: in closed
form for n = d + 1 points and up to one scalar equation for n = d + 2 (a hand's 3-5 fingertips;
plain floats around one LAPACK SVD), otherwise by an active-set Newton method in numpy with warm
starts; axes are kept continuous along a motion in every case.

All lengths are in metres (any consistent unit works; nothing here is unit-specific except the
documented absolute constants).
"""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin import mvee_kernel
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

# Relative slack on squared distances in Welzl's in-ball test: points on the boundary (cospherical
# sets) must not be re-inserted because of rounding, which would create degenerate supports. The
# returned radius is recomputed from the final centre, so containment does not depend on it.
_SPHERE_SLACK = 1e-10

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------------------------
# Input validation
# --------------------------------------------------------------------------------------------


def _as_array(points: ArrayLike) -> FloatArray:
    """``points`` as a float64 array of shape (n, 3), n >= 1, or raise (finiteness not checked)."""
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
    return arr


def _raise_not_finite() -> None:
    raise GeometryError(
        "points contain NaN or infinite values; remove or repair the non-finite rows first"
    )


def _as_points(points: ArrayLike) -> FloatArray:
    """Return ``points`` as a finite float64 array of shape (n, 3), n >= 1, or raise."""
    arr = _as_array(points)
    if not np.isfinite(arr).all():
        _raise_not_finite()
    return arr


def _as_rows(points: ArrayLike) -> tuple[list[list[float]], tuple[float, float, float]]:
    """:func:`_as_points` as a list of [x, y, z] rows of Python floats, for the plain-float code,
    and the coordinate sums (in row order, as numpy sums a small array along axis 0)."""
    arr = _as_array(points)
    rows = arr.tolist()
    sx = sy = sz = 0.0
    for x, y, z in rows:
        sx += x
        sy += y
        sz += z
    # A sum is finite only if every term is (inf and NaN propagate through it), so the sums
    # settle the common case; finite values whose sum overflows go to the exact test.
    if not math.isfinite(sx + sy + sz) and not np.isfinite(arr).all():
        _raise_not_finite()
    return rows, (sx, sy, sz)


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
# Minimum enclosing sphere (Welzl, move-to-front, plain floats)
# --------------------------------------------------------------------------------------------

# Points are (x, y, z, index) tuples relative to the first point: the index travels with a point
# through the move-to-front reordering, so the support of the final ball is known. The vector
# helpers only read the first three entries.
_Vec = tuple[float, ...]
_Ball = tuple[_Vec, float]  # centre, squared radius
_INDEX = operator.itemgetter(3)


def _sub(a: _Vec, b: _Vec) -> _Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a: _Vec, b: _Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: _Vec, b: _Vec) -> _Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dist2(a: _Vec, b: _Vec) -> float:
    dx, dy, dz = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return dx * dx + dy * dy + dz * dz


def _diametral(a: _Vec, b: _Vec) -> _Ball:
    c = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]))
    return c, _dist2(a, c)


def _circumcircle(a: _Vec, b: _Vec, c: _Vec) -> _Ball | None:
    """Smallest sphere through three points (centre in their plane); None if collinear.

    With u = b - a, v = c - a and w = u x v the centre is a + (|u|^2 v x w + |v|^2 w x u) /
    (2 |w|^2); written out in scalars (this runs in Welzl's inner loop).
    """
    ax, ay, az = a[0], a[1], a[2]
    ux, uy, uz = b[0] - ax, b[1] - ay, b[2] - az
    vx, vy, vz = c[0] - ax, c[1] - ay, c[2] - az
    wx, wy, wz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    ww = wx * wx + wy * wy + wz * wz
    uu = ux * ux + uy * uy + uz * uz
    vv = vx * vx + vy * vy + vz * vz
    # sin(angle at a) below 1e-12: the circle is numerically undefined.
    if ww <= 1e-24 * uu * vv or ww == 0.0:
        return None
    k = 0.5 / ww
    ox = (uu * (vy * wz - vz * wy) + vv * (wy * uz - wz * uy)) * k
    oy = (uu * (vz * wx - vx * wz) + vv * (wz * ux - wx * uz)) * k
    oz = (uu * (vx * wy - vy * wx) + vv * (wx * uy - wy * ux)) * k
    cx, cy, cz = ax + ox, ay + oy, az + oz
    # Radius from the farthest of the three so that rounding never leaves one outside.
    dx, dy, dz = b[0] - cx, b[1] - cy, b[2] - cz
    ex, ey, ez = c[0] - cx, c[1] - cy, c[2] - cz
    r2 = max(ox * ox + oy * oy + oz * oz, dx * dx + dy * dy + dz * dz, ex * ex + ey * ey + ez * ez)
    return (cx, cy, cz), r2


def _circumsphere(a: _Vec, b: _Vec, c: _Vec, d: _Vec) -> _Ball | None:
    """Sphere through four points; None if they are (numerically) coplanar.

    With u, v, w = b - a, c - a, d - a the centre is a + (|u|^2 v x w + |v|^2 w x u +
    |w|^2 u x v) / (2 u . (v x w)).
    """
    ax, ay, az = a[0], a[1], a[2]
    ux, uy, uz = b[0] - ax, b[1] - ay, b[2] - az
    vx, vy, vz = c[0] - ax, c[1] - ay, c[2] - az
    wx, wy, wz = d[0] - ax, d[1] - ay, d[2] - az
    p0, p1, p2 = vy * wz - vz * wy, vz * wx - vx * wz, vx * wy - vy * wx  # v x w
    q0, q1, q2 = wy * uz - wz * uy, wz * ux - wx * uz, wx * uy - wy * ux  # w x u
    r0, r1, r2 = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx  # u x v
    det = ux * p0 + uy * p1 + uz * p2
    uu = ux * ux + uy * uy + uz * uz
    vv = vx * vx + vy * vy + vz * vz
    ww = wx * wx + wy * wy + wz * wz
    if abs(det) <= 1e-12 * math.sqrt(uu * vv * ww) or det == 0.0:
        return None
    k = 0.5 / det
    ox = (uu * p0 + vv * q0 + ww * r0) * k
    oy = (uu * p1 + vv * q1 + ww * r1) * k
    oz = (uu * p2 + vv * q2 + ww * r2) * k
    cx, cy, cz = ax + ox, ay + oy, az + oz
    far = ox * ox + oy * oy + oz * oz
    for p in (b, c, d):
        dx, dy, dz = p[0] - cx, p[1] - cy, p[2] - cz
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > far:
            far = d2
    return (cx, cy, cz), far


def _small_meb(support: list[_Vec]) -> _Ball:
    """Enclosing ball of <= 4 points from its 2- and 3-point candidates (degenerate supports).

    Each candidate's radius is enlarged to reach every point, so the result always encloses the
    support; it is the exact minimum whenever the minimum is decided by 2 or 3 of the points,
    which is the case for the coplanar or collinear supports that end up here.
    """
    best: _Ball | None = None
    candidates: list[_Ball] = [_diametral(a, b) for a, b in itertools.combinations(support, 2)]
    for tri in itertools.combinations(support, 3):
        ball = _circumcircle(*tri)
        if ball is not None:
            candidates.append(ball)
    for centre, _ in candidates:
        r2 = max(_dist2(p, centre) for p in support)
        if best is None or r2 < best[1]:
            best = (centre, r2)
    assert best is not None
    return best


def _support_ball(support: list[_Vec], r2_max: float) -> _Ball:
    k = len(support)
    if k == 1:
        return support[0], 0.0
    if k == 2:
        return _diametral(support[0], support[1])
    ball = _circumcircle(*support) if k == 3 else _circumsphere(*support)
    # In exact arithmetic every ball Welzl builds is the minimum ball of a subset, hence no
    # larger than the answer (< the diameter bound r2_max); a larger one means a degenerate,
    # rounding-induced support, for which the subset's own enclosing ball is the sensible stand-in.
    if ball is None or ball[1] > r2_max:
        return _small_meb(support)
    return ball


def _welzl_mtf(
    pts: list[_Vec], end: int, support: list[_Vec], r2_max: float
) -> tuple[_Vec, float, list[_Vec]]:
    """Minimum ball of pts[:end] with ``support`` on its boundary; reorders pts (move-to-front).

    Returns the centre, the squared radius and the support list the ball was built from. The
    caller guarantees that such a ball exists (Welzl's invariant), up to rounding.
    """
    k = len(support)
    if k == 2:
        centre, r2 = _diametral(support[0], support[1])
    else:
        centre, r2 = _support_ball(support, r2_max)
    basis = support
    if k == 4:
        return centre, r2, basis
    limit = r2 * (1.0 + _SPHERE_SLACK)
    cx, cy, cz = centre[0], centre[1], centre[2]
    i = 0
    while i < end:
        p = pts[i]
        dx, dy, dz = p[0] - cx, p[1] - cy, p[2] - cz
        if dx * dx + dy * dy + dz * dz > limit:
            grown = support + [p]
            if p[3] < support[-1][3]:
                grown.sort(key=_INDEX)  # supports stay in index order (see _meb)
            centre, r2, basis = _welzl_mtf(pts, i, grown, r2_max)
            limit = r2 * (1.0 + _SPHERE_SLACK)
            cx, cy, cz = centre[0], centre[1], centre[2]
            # Move-to-front: points that forced a recomputation are tested first next time,
            # which makes the expected work linear; indices after i are unaffected.
            if i > 0:
                pts.insert(0, pts.pop(i))
        i += 1
    return centre, r2, basis


def _farthest(rel: list[_Vec], centre: _Vec) -> tuple[float, _Vec]:
    """Largest squared distance from ``centre`` to a point of ``rel``, and that point (first)."""
    cx, cy, cz = centre[0], centre[1], centre[2]
    worst, pivot = -1.0, rel[0]
    for p in rel:
        dx, dy, dz = p[0] - cx, p[1] - cy, p[2] - cz
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > worst:
            worst, pivot = d2, p
    return worst, pivot


def _barycentric_ok(support: list[_Vec]) -> bool:
    """Whether the circumcentre of 1-4 affinely independent points lies in their convex hull.

    Together with "every point inside", this is the optimality (KKT) condition of the minimum
    enclosing ball: the centre is a convex combination of the boundary points.
    """
    k = len(support)
    if k <= 2:
        return True  # a point; the midpoint of a segment
    a = support[0]
    if k == 3:
        # Circumcentre - a = beta_b u + beta_c v with beta_b ~ vv (uu - uv), beta_c ~ uu (vv - uv)
        # and beta_a ~ uv |u - v|^2 (all over 2 |u x v|^2): non-negative iff no angle is obtuse.
        u, v = _sub(support[1], a), _sub(support[2], a)
        uv = _dot(u, v)
        return uv >= 0.0 and _dot(u, u) >= uv and _dot(v, v) >= uv
    u, v, w = _sub(support[1], a), _sub(support[2], a), _sub(support[3], a)
    vw, wu, uv = _cross(v, w), _cross(w, u), _cross(u, v)
    det = _dot(u, vw)
    uu, vv, ww = _dot(u, u), _dot(v, v), _dot(w, w)
    # 2 det (circumcentre - a) = uu vw + vv wu + ww uv = 2 det (beta_b u + beta_c v + beta_d w);
    # dotting with vw, wu, uv (u . vw = v . wu = w . uv = det, the rest 0) isolates each beta.
    off = tuple(uu * vw[i] + vv * wu[i] + ww * uv[i] for i in range(3))
    scaled = (_dot(off, vw), _dot(off, wu), _dot(off, uv))  # 2 det^2 beta_{b, c, d}
    total = 2.0 * det * det
    return min(scaled) >= 0.0 and scaled[0] + scaled[1] + scaled[2] <= total


def _warm_ball(rel: list[_Vec], support: list[_Vec], r2_max: float) -> tuple[_Vec, float] | None:
    """Centre and largest squared distance of the ball of a hinted support, if it is the minimum.

    The ball through the support points is accepted when it is well defined (affinely
    independent support), its centre lies in their convex hull and no point is outside it by more
    than Welzl's own in-ball slack; else None.
    """
    k = len(support)
    if k >= 3:
        ball = _circumcircle(*support) if k == 3 else _circumsphere(*support)
        if ball is None or ball[1] > r2_max or not _barycentric_ok(support):
            return None
    else:
        ball = _support_ball(support, r2_max)
    # The same formulas on the same (index-ordered) support as in Welzl's run: the same bits.
    centre, r2 = ball
    limit = r2 * (1.0 + _SPHERE_SLACK)
    worst, _ = _farthest(rel, centre)
    if not 0.0 <= worst <= limit:  # NaN (overflowing coordinates) included
        return None
    return centre, worst


def _meb(
    rows: list[list[float]], hint: tuple[int, ...] | None
) -> tuple[list[float], float, tuple[int, ...]]:
    """Minimum enclosing ball: centre (absolute), radius and support indices (sorted).

    Every support list is kept in index order, so a ball is a function of its support set alone
    (its formulas see the points in one order): a warm start that finds the same support as the
    cold run returns the same bits.
    """
    ox, oy, oz = rows[0]
    # Working relative to a data point keeps circumcentre formulas free of large offsets.
    rel: list[_Vec] = [(x - ox, y - oy, z - oz, i) for i, (x, y, z) in enumerate(rows)]
    far2, pivot = 0.0, rel[0]
    for p in rel:
        d2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2]
        if d2 > far2:
            far2, pivot = d2, p
    # (2 * max |p - p0|)^2 bounds the squared diameter, and so any legitimate ball (slack x4).
    r2_max = 16.0 * far2 + 1e-300
    warm = None
    if hint is not None:
        support = [rel[i] for i in hint]
        warm = _warm_ball(rel, support, r2_max)
    if warm is not None:
        centre, worst = warm
    elif far2 == 0.0:
        centre, worst, support = rel[0], 0.0, [rel[0]]  # all points coincide
    else:
        # Pivoting (Gaertner): the farthest point outside the ball of the list L goes on the
        # boundary of the new ball of L + {it} and to the front of L. Each pivot strictly grows
        # the ball and L never repeats a point, so there are at most n pivots; move-to-front then
        # only ever scans the short list L rather than all n points. The first pivot, the point
        # farthest from p0 (found above), gives the ball on the segment from it to p0.
        front = [pivot, rel[0]]
        centre, r2 = _diametral(rel[0], pivot)
        support = [rel[0], pivot]
        done = False
        for _ in range(len(rel) - 1):
            worst, pivot = _farthest(rel, centre)
            if worst <= r2 * (1.0 + _SPHERE_SLACK):
                done = True
                break
            centre, r2, support = _welzl_mtf(front, len(front), [pivot], r2_max)
            front.insert(0, pivot)
        if not done:
            worst, _ = _farthest(rel, centre)
    centre_abs = [ox + centre[0], oy + centre[1], oz + centre[2]]
    # worst < 0 only if every distance is NaN (coordinates whose squares overflow).
    radius = math.sqrt(worst) if worst >= 0.0 else math.nan
    return centre_abs, radius, tuple([p[3] for p in support])


def min_enclosing_sphere(points: ArrayLike) -> tuple[FloatArray, float]:
    """Exact minimum enclosing sphere of a point set.

    Welzl's algorithm with move-to-front and Gaertner's pivoting, run on the points in their given
    order (deterministic; the sphere itself is unique, so any order gives the same result up to
    rounding). Supports of 2, 3 and 4 points use closed-form circumcentres; collinear or coplanar
    supports, which only rounding can produce, fall back to the support's own minimum ball.
    Coincident, collinear and coplanar inputs are all handled. Plain Python floats: about
    5-30 microseconds for 3-20 points. :func:`min_enclosing_sphere_warm` returns the same sphere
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
    centre, radius, _ = _meb(_as_rows(points)[0], None)
    return np.array(centre), radius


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
    rows = _as_rows(points)[0]
    hint = None
    if previous_support is not None:
        try:
            indices = sorted(map(operator.index, previous_support))
        except TypeError:
            raise GeometryError(
                f"previous_support must be a sequence of point indices or None, got "
                f"{previous_support!r}; pass the support returned by the last call"
            ) from None
        n = len(rows)
        if (
            1 <= len(indices) <= 4
            and indices[0] >= 0
            and indices[-1] < n
            and all(a < b for a, b in zip(indices, indices[1:], strict=False))
        ):
            hint = tuple(indices)
    centre, radius, support = _meb(rows, hint)
    return np.array(centre), radius, support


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
    # multiply-adds): mvee evaluates exactly these operations in plain floats when it enlarges a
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
    scalar equation, see :func:`synergy_kin.mvee_kernel.direct_weights`) or d = 1 (the two
    extreme points).

    Tolerance: with c = sum u_i z_i, S = sum u_i (z_i - c)(z_i - c)^T and g_i =
    (z_i - c)^T S^-1 (z_i - c), the solver stops when ``max g <= (1 + tol) d`` (the optimum has
    max g = d). The returned ellipsoid is ``{(z - c)^T S^-1 (z - c) <= max g}``, so it contains
    every point and its d-dimensional volume is at most ``(1 + tol)^(d / 2)`` times the minimum
    (a duality bound). ``gap`` reports ``max g / d - 1``. Mapped back to metres, it is enlarged by
    the rounding of that map if needed (relative eps * sigma_max / sigma_min, at most ~2e-7 for
    the thinnest hull :data:`RANK_TOL` admits), so that ``ellipsoid_contains(fit, points) <= 1``
    up to one rounding.

    The 3 - d directions missing from the hull get semi-axes ``thickness_fraction`` times the
    smallest fitted semi-axis and complete the fitted axes to a right-handed frame; when all points
    coincide (d = 0) the result is a sphere of radius :data:`DEGENERATE_RADIUS` at the point.

    Speed: the numeric work is compiled (:mod:`synergy_kin.mvee_kernel`); a warm-started fit of
    a hand's 4-5 fingertips costs a few microseconds, most of it two small LAPACK SVDs.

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
    n = points.shape[0]
    buf = np.empty(15 + n)
    if previous is None:
        rank, iterations, gap, converged = mvee_kernel.fit(
            points, tol, RANK_TOL, thickness_fraction, DEGENERATE_RADIUS, MAX_ITERATIONS,
            _NO_AXES, _NO_SEMI, _NO_WEIGHTS, -1, False, buf,
        )  # fmt: skip
    else:
        rank, iterations, gap, converged = mvee_kernel.fit(
            points, tol, RANK_TOL, thickness_fraction, DEGENERATE_RADIUS, MAX_ITERATIONS,
            previous.axes, previous.semi_axes, previous.weights, previous.rank, True, buf,
        )  # fmt: skip
    return EllipsoidFit._fresh(buf, rank, iterations, gap, converged)
