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
from scipy.linalg.lapack import dgesdd as _gesdd
from scipy.linalg.lapack import dsyevd as _syevd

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

# Singular values below this many units of rounding of the coordinates are treated as zero even
# when RANK_TOL would keep them: centring alone perturbs each coordinate by ~eps * |p|.
_ROUNDOFF_FACTOR = 100.0
# Relative slack on squared distances in Welzl's in-ball test: points on the boundary (cospherical
# sets) must not be re-inserted because of rounding, which would create degenerate supports. The
# returned radius is recomputed from the final centre, so containment does not depend on it.
_SPHERE_SLACK = 1e-10
# Relative Tikhonov term on the Newton Hessian: it is singular when the support holds duplicate or
# symmetric points (e.g. a cube's vertices), where log det is flat along the null space anyway.
_HESSIAN_REG = 1e-12
_ARMIJO = 1e-4
_EPS = float(np.finfo(np.float64).eps)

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


def _svd(a: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Thin SVD ``u, s, vt`` of a small matrix: LAPACK's dgesdd, the routine numpy.linalg.svd
    uses, called directly (numpy's wrapper costs more than the decomposition at this size)."""
    u, s, vt, info = _gesdd(a, 1, 0)  # compute_uv=1, full_matrices=0
    if info != 0:  # pragma: no cover - not seen for finite input; numpy raises LinAlgError then
        u, s, vt = np.linalg.svd(np.asarray(a, dtype=np.float64), full_matrices=False)
    return u, s, vt


def _hull_rows(
    rows: list[list[float]], sums: tuple[float, float, float], rank_tol: float
) -> tuple[list[float], FloatArray, list[float], list[list[float]], int]:
    """SVD of the centred points: centroid, whitened coordinates U (n x 3 array), singular values,
    right basis V as rows of ``vt`` (``vt[i]`` is the i-th basis direction), and the rank."""
    n = len(rows)
    cx, cy, cz = sums[0] / n, sums[1] / n, sums[2] / n
    centred = [[x - cx, y - cy, z - cz] for x, y, z in rows]
    if n < 3:
        # Zero rows change neither the singular values nor V, and give a full 3 x 3 V.
        centred += [[0.0, 0.0, 0.0]] * (3 - n)
    u, s, vt = _svd(centred)
    sv = s.tolist()
    # |p| <= |centroid| + s[0] bounds the coordinates whose rounding sets the noise floor.
    scale = math.sqrt(cx * cx + cy * cy + cz * cz) + sv[0]
    floor = _ROUNDOFF_FACTOR * _EPS * scale * math.sqrt(n)
    threshold = max(rank_tol * sv[0], floor)
    rank = (sv[0] > threshold) + (sv[1] > threshold) + (sv[2] > threshold)  # sv is sorted
    return [cx, cy, cz], u if n >= 3 else u[:n], sv, vt.tolist(), rank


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
    rows, sums = _as_rows(points)
    rank_tol = _positive_float(rank_tol, "rank_tol", upper=1.0)
    centroid, _, _, vt, rank = _hull_rows(rows, sums, rank_tol)
    return np.array(centroid), np.array(vt[:rank]).reshape(rank, 3).T.copy(), rank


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
        cls,
        center: list[float],
        semi_axes: list[float],
        cols: list[list[float]],
        rank: int,
        iterations: int,
        weights: list[float],
        gap: float,
        converged: bool,
    ) -> EllipsoidFit:
        """Build from plain lists (``cols``: the axes as columns), without the defensive copies
        of the public constructor.

        The four arrays are read-only views of one array. The lists are kept too, for the next
        fit of a motion (see _plain).
        """
        (a0, b0, c0), (a1, b1, c1), (a2, b2, c2) = cols
        # one array, not np.frombuffer over packed bytes: with NumPy 2.4, reshaped views of
        # frombuffer arrays were seen to leak their buffer (~200 bytes a fit, every step)
        buf = np.array([*center, *semi_axes, a0, a1, a2, b0, b1, b2, c0, c1, c2, *weights])
        buf.flags.writeable = False
        fit = object.__new__(cls)
        attrs = fit.__dict__
        attrs["center"] = buf[0:3]
        attrs["semi_axes"] = buf[3:6]
        attrs["axes"] = buf[6:15].reshape(3, 3)
        attrs["rank"] = rank
        attrs["iterations"] = iterations
        attrs["weights"] = buf[15:]
        attrs["gap"] = gap
        attrs["converged"] = converged
        attrs["_plain"] = (cols, semi_axes, weights)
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


def _cold_start(z: FloatArray) -> FloatArray:
    """Starting weights: uniform for few points, else Kumar-Yildirim's 2d extreme points.

    Kumar-Yildirim take the two extremes along a direction orthogonal to the span of the
    previous extremes' differences, d times, so the chosen points always span the hull, and the
    start is already within a factor O(d) of the optimum; for d = 1 it is the exact answer. With
    d >= 2 and n <= 2 (d + 1) all points are used, which makes n = d + 1 exact at iteration 0.
    """
    n, d = z.shape
    u = np.zeros(n)
    if d >= 2 and n <= 2 * (d + 1):
        u[:] = 1.0 / n
        return u
    spanned: list[FloatArray] = []
    for axis in range(d):
        direction = np.zeros(d)
        direction[axis] = 1.0
        for b in spanned:
            direction -= (direction @ b) * b
        proj = z @ direction
        hi, lo = int(proj.argmax()), int(proj.argmin())
        u[hi] = u[lo] = 1.0
        diff = z[hi] - z[lo]
        for b in spanned:
            diff -= (diff @ b) * b
        spanned.append(diff / np.linalg.norm(diff))
    return u / u.sum()


class _SingularStart(Exception):
    """The starting weights do not span the hull (raised to fall back to a cold start)."""


def _logdet(q: FloatArray) -> float:
    sign, value = np.linalg.slogdet(q)
    return float(value) if sign > 0.0 else -math.inf


def _solve_dual(
    x: FloatArray, u: FloatArray, tol: float, max_iter: int
) -> tuple[FloatArray, FloatArray, float, int, bool]:
    """Maximise log det(X^T diag(u) X) over the simplex (the MVEE dual) by active-set Newton.

    ``x`` holds the lifted points [z_i, 1] (n x m, m = d + 1). With omega_i = x_i^T Q^-1 x_i, the
    optimum has omega <= m everywhere and = m on the support; the stopping test is
    max omega <= (1 + tol) d + 1, i.e. max g_i <= (1 + tol) d with g_i = omega_i - 1.

    The Hessian of -log det on the working set W is H = (K_WW)**2 with K = X Q^-1 X^T, and since
    H u_W = omega_W, the equality-constrained Newton step is du = u_W - H^-1 1 / (1^T H^-1 1)
    (one solve). Each iteration puts the most violating point in W (Newton from u_j = 0, or a
    closed-form Khachiyan step toward it when Newton would not raise u_j) and steps with a ratio
    test (a point reaching zero weight leaves the support). A support of exactly m points is a
    simplex, whose optimum (uniform weights) is set directly. -log det is self-concordant, so a
    step t with t * delta <= 1/2 (delta the Newton decrement) provably increases log det; longer
    steps are accepted by an Armijo test, backtracking at worst to the damped 1 / (1 + delta).

    Returns
    -------
    u, Q, max omega, iterations, converged
    """
    n, m = x.shape
    target = (1.0 + tol) * (m - 1) + 1.0
    reg = _HESSIAN_REG * m * m
    ones = np.ones(n)
    u = u.copy()
    active = u > 0.0
    if np.count_nonzero(active) == m:
        u[active] = 1.0 / m
    q = (x.T * u) @ x
    for it in range(max_iter + 1):
        try:
            y = x @ np.linalg.inv(q)
        except np.linalg.LinAlgError:
            raise _SingularStart from None
        omega = np.einsum("ij,ij->i", y, x)
        j = int(omega.argmax())
        w_max = float(omega[j])
        if not math.isfinite(w_max) or float(omega.min()) < 1.0 - 1e-6:
            # omega_i >= 1 holds for any positive definite Q: a violation means Q is singular.
            raise _SingularStart
        if w_max <= target or it == max_iter:
            return u, q, w_max, it, w_max <= target
        adding = not active[j]
        active[j] = True
        k = np.count_nonzero(active)
        if k == n:
            # Everything in the support (typical for a handful of points): skip the gathers.
            uw, h, omega_w = u, y @ x.T, omega
        else:
            uw, h, omega_w = u[active], y[active] @ x[active].T, omega[active]
        h *= h
        h.flat[:: k + 1] += reg
        z = np.linalg.solve(h, ones[:k])
        du = uw - z / z.sum()
        if adding and du[np.count_nonzero(active[:j])] <= 0.0:
            # Khachiyan's exact line search toward the vertex e_j: log det rises as omega_j > m.
            alpha = (w_max - m) / (m * (w_max - 1.0))
            u *= 1.0 - alpha
            u[j] += alpha
            q = (x.T * u) @ x
            continue
        u, q = _newton_step(x, u, q, active, uw, du, float(omega_w @ du))
        active = u > 0.0
        if np.count_nonzero(active) == m:
            u[active] = 1.0 / m
            q = (x.T * u) @ x
    raise AssertionError("unreachable")  # pragma: no cover


def _newton_step(
    x: FloatArray,
    u: FloatArray,
    q: FloatArray,
    active: NDArray[np.bool_],
    uw: FloatArray,
    du: FloatArray,
    slope: float,
) -> tuple[FloatArray, FloatArray]:
    """Step u[active] += t du, t <= 1, keeping u >= 0 and increasing log det; returns u, Q."""
    delta = math.sqrt(max(slope, 0.0))
    safe = 0.5 / delta if delta > 0.5 else 1.0
    damped = 1.0 / (1.0 + delta)
    shrink = du < 0.0
    t, block = 1.0, -1
    if shrink.any():
        ratios = uw[shrink] / -du[shrink]
        r = int(ratios.argmin())
        if ratios[r] <= 1.0:
            t, block = float(ratios[r]), int(shrink.nonzero()[0][r])
    phi = None
    while True:
        new = uw + t * du
        if block >= 0:
            # The blocking point leaves the support exactly, not as a rounding residue.
            new[block] = 0.0
        np.maximum(new, 0.0, out=new)
        trial = u.copy()
        trial[active] = new / new.sum()
        q_new = (x.T * trial) @ x
        if t <= safe or t <= damped:
            return trial, q_new
        if phi is None:
            phi = _logdet(q)
        if _logdet(q_new) >= phi + _ARMIJO * t * slope:
            return trial, q_new
        t, block = max(0.5 * t, damped), -1


_PERMUTATIONS = tuple(itertools.permutations(range(3)))
# A row of |dots| whose largest entry exceeds the others by this factor decides its slot alone.
_DOMINANCE = 1.0 + 1e-6


def _dominant_permutation(dots: list[list[float]]) -> tuple[int, int, int] | None:
    """The permutation taking each row's clearly largest |entry|, if those are distinct columns.

    It then beats every other permutation term by term, so it is what the search over all six
    returns; None when some row has no clear winner or two rows want the same column.
    """
    perm = []
    largest = []
    for row in dots:
        a, b, c = abs(row[0]), abs(row[1]), abs(row[2])
        if a > b and a > c:
            j, top, second = 0, a, max(b, c)
        elif b > c:
            j, top, second = 1, b, max(a, c)
        else:
            j, top, second = 2, c, max(a, b)
        if not top > _DOMINANCE * second:
            return None
        perm.append(j)
        largest.append(top)
    # The margins must also stand out of the rounding of the three-term sums being compared.
    if perm[0] == perm[1] or perm[0] == perm[2] or perm[1] == perm[2]:
        return None
    if min(largest) < 1e-6 * max(largest):
        return None
    return perm[0], perm[1], perm[2]


def _plain(fit: EllipsoidFit) -> tuple[list[list[float]], list[float], list[float]]:
    """Axes (as columns), semi-axes and weights of a fit as lists of floats.

    Fits made here carry them (their arrays are immutable, so they cannot go stale); fits from
    the public constructor are converted.
    """
    plain = fit.__dict__.get("_plain")
    if plain is None:
        return fit.axes.T.tolist(), fit.semi_axes.tolist(), fit.weights.tolist()
    return plain  # type: ignore[no-any-return]


def _rank_order(semi: list[float]) -> tuple[int, int, int]:
    """Rank of each entry in descending order: where axis i of a fit would sit once sorted.

    Fits are made with sorted semi-axes and then permuted to follow the previous fit, so a
    previous fit's slot i most likely matches the new axis of the same rank.
    """
    a, b, c = semi
    ra = (b > a) + (c > a)
    rb = (a >= b) + (c > b)
    rc = (a >= c) + (b >= c)
    if ra == rb or ra == rc or rb == rc:  # only for NaN
        return (0, 1, 2)
    return (ra, rb, rc)


def _guess_permutation(
    cols: list[list[float]], prev: list[list[float]], order: tuple[int, int, int]
) -> list[float] | None:
    """Check the likely matching without the full dot matrix: previous axis i -> new ``order[i]``.

    ``cols`` is orthonormal, so previous axis p_i (``prev[i]``) has coordinates p_i . cols[k] in
    it and ``|p_i . cols[k]|^2 <= |p_i|^2 - (p_i . cols[order[i]])^2`` for k != order[i]. When
    that bound puts every other entry of row i well below the guessed one (by a factor > 1.2),
    the guess is each row's dominant entry, hence what :func:`_search_permutation` would pick.
    Returns the guessed dots, or None.
    """
    (p0, p1, p2), (q0, q1, q2), (r0, r1, r2) = prev
    a, b, c = cols[order[0]], cols[order[1]], cols[order[2]]
    d0 = p0 * a[0] + p1 * a[1] + p2 * a[2]
    d1 = q0 * b[0] + q1 * b[1] + q2 * b[2]
    d2 = r0 * c[0] + r1 * c[1] + r2 * c[2]
    # dot^2 > 0.6 |p_i|^2: the other entries are below sqrt(0.4) |p_i| < |dot| / 1.2.
    if not (
        d0 * d0 > 0.6 * (p0 * p0 + p1 * p1 + p2 * p2)
        and d1 * d1 > 0.6 * (q0 * q0 + q1 * q1 + q2 * q2)
        and d2 * d2 > 0.6 * (r0 * r0 + r1 * r1 + r2 * r2)
    ):
        return None
    big = max(abs(d0), abs(d1), abs(d2))
    if min(abs(d0), abs(d1), abs(d2)) < 1e-6 * big:
        return None
    return [d0, d1, d2]


def _match_previous(
    cols: list[list[float]], semi: list[float], previous: EllipsoidFit
) -> tuple[list[list[float]], list[float]]:
    """Reorder and sign-flip the axes ``cols`` so that axis i follows ``previous.axes[:, i]``.

    ``cols`` is a rotation (its third column the cross product of the first two). The rank
    order of the previous semi-axes is the likely permutation, tried first (see
    :func:`_guess_permutation`).
    """
    prev, prev_semi, _ = _plain(previous)
    order = _rank_order(prev_semi)
    signed = _guess_permutation(cols, prev, order)
    if signed is not None:
        i, j, k = order
    else:
        signed, (i, j, k) = _search_permutation(cols, prev)
    out = [cols[i], cols[j], cols[k]]
    flips = 0
    for slot in range(3):
        if signed[slot] < 0.0:
            x, y, z = out[slot]
            out[slot] = [-x, -y, -z]
            flips += 1
    # det(out) = sign(permutation) (-1)^flips det(cols), and det(cols) = +1.
    if (flips + (j != (i + 1) % 3)) % 2:
        # Only possible after a jump of more than 90 degrees between two fits: give up the sign of
        # the least aligned axis rather than handedness.
        worst = min(range(3), key=lambda slot: abs(signed[slot]))
        x, y, z = out[worst]
        out[worst] = [-x, -y, -z]
    return out, [semi[i], semi[j], semi[k]]


def _search_permutation(
    cols: list[list[float]], prev: list[list[float]]
) -> tuple[list[float], tuple[int, ...]]:
    """Each new axis takes the slot of the previous axis it is most aligned with: the best of the
    6 permutations by total |dot|. Returns the matched dots and the permutation."""
    # dots[i][k]: previous axis i . new axis k
    dots = [[p[0] * c[0] + p[1] * c[1] + p[2] * c[2] for c in cols] for p in prev]
    perm = _dominant_permutation(dots)
    if perm is None:
        perm = max(
            _PERMUTATIONS,
            key=lambda p: abs(dots[0][p[0]]) + abs(dots[1][p[1]]) + abs(dots[2][p[2]]),
        )
    return [dots[0][perm[0]], dots[1][perm[1]], dots[2][perm[2]]], perm


def _fit_weights(
    x: FloatArray, tol: float, previous: EllipsoidFit | None, start: list[float] | None = None
) -> tuple[FloatArray, FloatArray, float, int, bool]:
    """Solve the dual from ``start``, else the previous weights if usable, else a cold start."""
    n, m = x.shape
    if start is not None:
        try:
            return _solve_dual(x, np.array(start), tol, MAX_ITERATIONS)
        except _SingularStart:
            pass
    if previous is not None and previous.rank == m - 1 and previous.weights.shape == (n,):
        weights = previous.weights
        total = float(weights.sum())
        if math.isfinite(total) and total > 0.0 and float(weights.min()) >= 0.0:
            try:
                return _solve_dual(x, weights / total, tol, MAX_ITERATIONS)
            except _SingularStart:
                pass  # the previous support no longer spans the hull
    try:
        return _solve_dual(x, _cold_start(x[:, :-1]), tol, MAX_ITERATIONS)
    except _SingularStart:
        return _uniform_solution(x, tol)


def _uniform_solution(x: FloatArray, tol: float) -> tuple[FloatArray, FloatArray, float, int, bool]:
    """Last resort, unconverged: uniform weights, for which Q = diag(1/n, ..., 1/n, 1).

    Whitened coordinates are orthonormal and centred, so this Q is perfectly conditioned; only
    rounding on a pathological start can make the solver need it.
    """
    n = x.shape[0]
    u, q, w_max, _, _ = _solve_dual(x, np.full(n, 1.0 / n), tol, 0)
    return u, q, w_max, 0, False


def _centre_and_cholesky(q: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """Whitened centre c and Cholesky factor of S = Q_zz - c c^T (the Schur complement)."""
    d = q.shape[0] - 1
    c = q[:d, d]
    try:
        return c, np.linalg.cholesky(q[:d, :d] - c[:, None] * c)
    except np.linalg.LinAlgError:
        return None


# --------------------------------------------------------------------------------------------
# MVEE of n = d + 1 and n = d + 2 points, in plain floats
# --------------------------------------------------------------------------------------------

_ROOT_ITERATIONS = 80


def _direct_weights(
    lev: list[float], d: int, hint: list[float] | None = None
) -> list[float] | None:
    """Optimal dual weights of n = d + 2 whitened points spanning d dimensions, or None.

    The whitened points z_i (rows of U, orthonormal columns orthogonal to 1) have a single affine
    dependency lambda (sum lambda_i z_i = 0, sum lambda_i = 0); I - 1 1^T / n - U U^T projects
    onto it, so ``a_i = lambda_i^2 / |lambda|^2 = 1 - 1/n - |z_i|^2`` (``lev`` holds |z_i|^2).
    By Cauchy-Binet det(sum u_i x_i x_i^T), x_i = [z_i; 1], is proportional to
    ``prod(u) * sum_i a_i / u_i`` (the minor without row i is proportional to lambda_i). With
    m = d + 1 and A = sum a_i / u_i, its stationary points on the simplex solve
    ``m A u_i^2 - A u_i + a_i = 0``: ``u_i = (1 +- sqrt(1 - 4 m a_i / A)) / (2 m)``.

    Let k have the largest a_k. If ``a_k >= sum_{j != k} a_j``, point k lies in the ellipsoid of
    the simplex of the others (its barycentric coordinates b there have |b|^2 = that sum / a_k),
    which with weights 1/m is then optimal. Otherwise every weight is positive, only u_k may take
    the minus sign, and with ``tau^2 = 1 - 4 m a_k / A`` (u_k = (1 + tau) / (2m), u_j = (1 + r_j)
    / (2m), r_j = sqrt(1 - (1 - tau^2) b_j), b_j = a_j / a_k), sum u = 1 reads
    ``psi(tau) = sum_{j != k} r_j + tau - (m - 1) = 0``. psi is convex on [-1, 1] (each r_j is a
    hyperbola in tau), psi(-1) = 0 (the simplex), psi'(-1) = 1 - sum b < 0 and psi(1) = 2: the
    root in (-1, 1) is unique. Dividing out the trivial root (r_j - 1 = -(1 - tau^2) b_j /
    (1 + r_j)) leaves ``phi(tau) = 1 - (1 - tau) sum_j b_j / (1 + r_j)``, negative at -1 and 1 at
    1, whose root is found by Newton's method safeguarded by bisection, from the previous step's
    u_k when ``hint`` (the previous weights) is given. The caller verifies the result (max g) as
    it would any start.
    """
    n = d + 2
    m = d + 1
    base = 1.0 - 1.0 / n
    a = [base - h for h in lev]
    ak = max(a)
    k = a.index(ak)
    if not ak > 0.0:
        return None
    if ak >= sum(a) - ak:
        u = [1.0 / m] * n
        u[k] = 0.0
        return u
    # b_j <= 1 keeps the square roots real; a rounding-negative a_j is clipped to 0.
    b = [max(aj, 0.0) / ak for aj in a]
    del b[k]
    lo, hi = -1.0, 1.0
    tau = 2.0 * m * hint[k] - 1.0 if hint is not None else 1.0 - 2.0 / sum(b)
    if not lo < tau < hi:
        tau = 0.0
    before = last = math.inf
    for _ in range(_ROOT_ITERATIONS):
        w = 1.0 - tau * tau
        f = df = 0.0
        for bj in b:
            r = math.sqrt(1.0 - w * bj)
            q = 1.0 / (1.0 + r)
            f += bj * q
            if r > 0.0:
                df += bj * bj * q * q / r
        phi = 1.0 - (1.0 - tau) * f
        if phi == 0.0:
            break
        if phi > 0.0:
            hi = tau
        else:
            lo = tau
        slope = f + (1.0 - tau) * tau * df  # phi'(tau)
        new = tau - phi / slope if slope > 0.0 else math.nan
        newton = lo < new < hi and abs(new - tau) <= 0.5 * before
        if not newton:
            new = 0.5 * (lo + hi)  # Newton left the bracket or stalls: bisect
        step = abs(new - tau)
        before, last = last, step
        tau = new
        # A Newton step of 3e-8 leaves an error of about 1e-15 (quadratic convergence; phi is
        # smooth unless two a's nearly tie, and the caller's check catches any shortfall).
        if (newton and step <= 3e-8) or hi - lo <= 1e-15:
            break
    w = 1.0 - tau * tau
    u = [1.0 + math.sqrt(1.0 - w * bj) for bj in b]
    u.insert(k, 1.0 + tau)
    total = sum(u)
    return [v / total for v in u]


def _uniform_g(z: list[list[float]], d: int) -> tuple[list[float], list[float], float] | None:
    """Mean c, every g_i and n |c|^2 at uniform weights, for whitened z (rows of U).

    U has orthonormal columns, so sum z z^T / n = I / n and S = I / n - c c^T, whose inverse
    (Sherman-Morrison) gives ``g_i = n |w_i|^2 + n^2 (w_i . c)^2 / (1 - n |c|^2)``, w_i = z_i - c.
    c is rounding (the columns of U are orthogonal to 1) but not negligible in a thin direction,
    where U amplifies the rounding of the centring by sigma_max / sigma. None if degenerate.
    """
    n = len(z)
    if d == 3:
        c0 = c1 = c2 = 0.0
        for x, y, w in z:
            c0 += x
            c1 += y
            c2 += w
        c0, c1, c2 = c0 / n, c1 / n, c2 / n
        cc = c0 * c0 + c1 * c1 + c2 * c2
        den = 1.0 - n * cc
        if not den > 0.0:
            return None
        k = n * n / den
        g = []
        for x, y, w in z:
            w0, w1, w2 = x - c0, y - c1, w - c2
            t = w0 * c0 + w1 * c1 + w2 * c2
            g.append(n * (w0 * w0 + w1 * w1 + w2 * w2) + k * t * t)
        return [c0, c1, c2], g, n * cc
    if d == 2:
        c0 = c1 = 0.0
        for row in z:
            c0 += row[0]
            c1 += row[1]
        c0, c1 = c0 / n, c1 / n
        cc = c0 * c0 + c1 * c1
        den = 1.0 - n * cc
        if not den > 0.0:
            return None
        k = n * n / den
        g = []
        for row in z:
            w0, w1 = row[0] - c0, row[1] - c1
            t = w0 * c0 + w1 * c1
            g.append(n * (w0 * w0 + w1 * w1) + k * t * t)
        return [c0, c1], g, n * cc
    c = [0.0] * d
    for row in z:
        for i in range(d):
            c[i] += row[i]
    c = [v / n for v in c]
    cc = sum(v * v for v in c)
    den = 1.0 - n * cc
    if not den > 0.0:
        return None
    k = n * n / den
    g = []
    for row in z:
        w = [row[i] - c[i] for i in range(d)]
        t = sum(w[i] * c[i] for i in range(d))
        g.append(n * sum(v * v for v in w) + k * t * t)
    return c, g, n * cc


def _moments3(
    z: list[list[float]], u: list[float]
) -> tuple[list[float], list[list[float]], float] | None:
    """c = sum u z, the Cholesky factor L of S = sum u z z^T - c c^T and the largest
    g_i = (z_i - c)^T S^-1 (z_i - c), for 3-D z and weights summing to 1; None unless S > 0."""
    c0 = c1 = c2 = s00 = s01 = s02 = s11 = s12 = s22 = 0.0
    for (x0, x1, x2), w in zip(z, u, strict=True):
        a0, a1, a2 = w * x0, w * x1, w * x2
        c0 += a0
        c1 += a1
        c2 += a2
        s00 += a0 * x0
        s01 += a0 * x1
        s02 += a0 * x2
        s11 += a1 * x1
        s12 += a1 * x2
        s22 += a2 * x2
    v = s00 - c0 * c0
    if not v > 0.0:
        return None
    l00 = math.sqrt(v)
    l10 = (s01 - c0 * c1) / l00
    l20 = (s02 - c0 * c2) / l00
    v = s11 - c1 * c1 - l10 * l10
    if not v > 0.0:
        return None
    l11 = math.sqrt(v)
    l21 = (s12 - c1 * c2 - l20 * l10) / l11
    v = s22 - c2 * c2 - l20 * l20 - l21 * l21
    if not v > 0.0:
        return None
    l22 = math.sqrt(v)
    g_max = 0.0
    for x0, x1, x2 in z:
        y0 = (x0 - c0) / l00
        y1 = (x1 - c1 - l10 * y0) / l11
        y2 = (x2 - c2 - l20 * y0 - l21 * y1) / l22
        g = y0 * y0 + y1 * y1 + y2 * y2
        if g > g_max:
            g_max = g
    return [c0, c1, c2], [[l00, 0.0, 0.0], [l10, l11, 0.0], [l20, l21, l22]], g_max


def _moments(
    z: list[list[float]], u: list[float], d: int
) -> tuple[list[float], list[list[float]], float] | None:
    """:func:`_moments3` for any dimension d (rows of z may be longer; the first d are used)."""
    c = [0.0] * d
    s = [[0.0] * d for _ in range(d)]
    for row, w in zip(z, u, strict=True):
        for i in range(d):
            a = w * row[i]
            c[i] += a
            for j in range(i + 1):
                s[i][j] += a * row[j]
    low = [[0.0] * d for _ in range(d)]
    for j in range(d):
        v = s[j][j] - c[j] * c[j] - sum(low[j][k] * low[j][k] for k in range(j))
        if not v > 0.0:
            return None
        low[j][j] = math.sqrt(v)
        for i in range(j + 1, d):
            off = s[i][j] - c[i] * c[j] - sum(low[i][k] * low[j][k] for k in range(j))
            low[i][j] = off / low[j][j]
    g_max = 0.0
    for row in z:
        y = [0.0] * d
        for i in range(d):
            y[i] = (row[i] - c[i] - sum(low[i][k] * y[k] for k in range(i))) / low[i][i]
        g_max = max(g_max, sum(v * v for v in y))
    return c, low, g_max


# A scatter matrix whose smallest eigenvalue is at least this fraction of the largest (singular
# values 1e-3 apart, a million times RANK_TOL) is 3-D beyond doubt, whatever rounding an SVD of
# the points would see: the hull SVD can be skipped.
_CERTAIN_3D = 1e-6
# Closed forms from a 3 x 3 eigen-decomposition of the scatter matrix (not the SVD of the
# points) are used only when its eigenvalues are at least this fraction of the largest (singular
# values 1e-2 apart): then its rounding costs at most ~eps / _CERTAIN_EIGEN ~ 1e-12 of relative
# accuracy on the thinnest semi-axis. Thinner sets go through the SVD.
_CERTAIN_EIGEN = 1e-4


def _centred_twice(
    rows: list[list[float]], sums: tuple[float, float, float]
) -> tuple[list[float], list[list[float]]]:
    """Exact-as-possible centroid and centred points: centred once with the rounded centroid,
    then again with the (tiny) mean of the result, which matters for points far from the
    origin."""
    n = len(rows)
    cx, cy, cz = sums[0] / n, sums[1] / n, sums[2] / n
    mx = my = mz = 0.0
    for x, y, z in rows:
        mx += x - cx
        my += y - cy
        mz += z - cz
    mx, my, mz = mx / n, my / n, mz / n
    w = [[(x - cx) - mx, (y - cy) - my, (z - cz) - mz] for x, y, z in rows]
    return [cx + mx, cy + my, cz + mz], w


def _max_whitened(low: tuple[float, ...], points: list[_Vec]) -> float:
    """max_i |L^-1 p_i|^2 for the 3x3 Cholesky factor ``low`` (l00, l10, l11, l20, l21, l22)."""
    l00, l10, l11, l20, l21, l22 = low
    g_max = 0.0
    for x, y, z in points:
        y0 = x / l00
        y1 = (y - l10 * y0) / l11
        y2 = (z - l20 * y0 - l21 * y1) / l22
        g = y0 * y0 + y1 * y1 + y2 * y2
        if g > g_max:
            g_max = g
    return g_max


def _certified_cholesky(
    w: list[list[float]], centroid: list[float], threshold: float
) -> tuple[float, float, float, float, float, float] | None:
    """Cholesky factor (l00, l10, l11, l20, l21, l22) of the scatter matrix sum w w^T of centred
    points, if it certifies that they span 3-D by far under :func:`affine_hull`'s rule.

    sigma_3^2 >= det / sigma_1^4 and sigma_1^2 <= tr, so sigma_3 / sigma_1 >= sqrt(det / tr^3)
    (required > sqrt(threshold), a fraction >= 1e-3, beyond RANK_TOL by 1e6) and sigma_3 >=
    sqrt(det) / tr, required to clear the rounding floor of :func:`_hull_rows` by a factor 1e3 (it
    only matters for points ~1e10 times farther out than their spread).
    """
    c00 = c01 = c02 = c11 = c12 = c22 = 0.0
    for x, y, z in w:
        c00 += x * x
        c01 += x * y
        c02 += x * z
        c11 += y * y
        c12 += y * z
        c22 += z * z
    low = _cholesky3(c00, c01, c02, c11, c12, c22)
    if low is None:
        return None
    l00, l10, l11, l20, l21, l22 = low
    det = l00 * l11 * l22
    det *= det  # not ** 2, which raises on overflow
    tr = c00 + c11 + c22
    cx, cy, cz = centroid
    floor = _ROUNDOFF_FACTOR * _EPS * (math.sqrt(cx * cx + cy * cy + cz * cz) + math.sqrt(tr))
    tf = tr * floor
    if not (det > threshold * tr * tr * tr and det > 1e6 * len(w) * tf * tf):
        return None
    return low


def _cholesky3(
    c00: float, c01: float, c02: float, c11: float, c12: float, c22: float
) -> tuple[float, float, float, float, float, float] | None:
    """Cholesky factor (l00, l10, l11, l20, l21, l22) of a symmetric 3 x 3 matrix; None unless
    it is positive definite (NaN included)."""
    if not c00 > 0.0:
        return None
    l00 = math.sqrt(c00)
    l10, l20 = c01 / l00, c02 / l00
    v = c11 - l10 * l10
    if not v > 0.0:
        return None
    l11 = math.sqrt(v)
    l21 = (c12 - l20 * l10) / l11
    v = c22 - l20 * l20 - l21 * l21
    if not v > 0.0:
        return None
    return l00, l10, l11, l20, l21, math.sqrt(v)


def _leverages(
    w: list[list[float]], chol: tuple[float, float, float, float, float, float]
) -> list[float]:
    """|L^-1 w_i|^2, the leverages of centred points (L L^T = sum w w^T)."""
    l00, l10, l11, l20, l21, l22 = chol
    out = []
    for x, y, z in w:
        y0 = x / l00
        y1 = (y - l10 * y0) / l11
        y2 = (z - l20 * y0 - l21 * y1) / l22
        out.append(y0 * y0 + y1 * y1 + y2 * y2)
    return out


def _fit_tetrahedron(
    rows: list[list[float]], sums: tuple[float, float, float]
) -> tuple[list[float], list[list[float]], list[float], float] | None:
    """Four points certainly spanning 3-D: centre, axes (columns), semi-axes, max g.

    The closed form of n = d + 1 (uniform weights, centre = centroid, S = C / n for the scatter
    matrix C of the centred points): g_i = n |L^-1 w_i|^2 (= d up to rounding) and the ellipsoid
    has the eigenvectors of C as axes and sqrt(g_max lambda / n) as semi-axes; one LAPACK
    eigen-decomposition of the 3 x 3 C. None unless certified (:data:`_CERTAIN_EIGEN`).
    """
    centroid, w = _centred_twice(rows, sums)
    chol = _certified_cholesky(w, centroid, _CERTAIN_EIGEN)
    if chol is None:
        return None
    l00, l10, l11, l20, l21, l22 = chol
    g_max = _max_whitened(chol, w)
    g_max *= 4.0
    # C = L L^T, rebuilt from the factor (the same matrix, to rounding, as the sums were).
    c10, c20 = l10 * l00, l20 * l00
    c21 = l20 * l10 + l21 * l11
    scatter = [
        [l00 * l00, c10, c20],
        [c10, l10 * l10 + l11 * l11, c21],
        [c20, c21, l20 * l20 + l21 * l21 + l22 * l22],
    ]
    lam, vec, info = _syevd(scatter)
    l0, l1, l2 = lam.tolist()  # ascending
    if info != 0 or not l0 > 0.0:  # pragma: no cover - excluded by the certificate
        return None
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = vec.tolist()  # eigenvectors are columns
    k = 0.25 * g_max
    semi = [math.sqrt(k * l2), math.sqrt(k * l1), math.sqrt(k * l0)]
    return centroid, [[a2, b2, c2], [a1, b1, c1], [a0, b0, c0]], semi, g_max


def _fit_triangle(
    rows: list[list[float]], sums: tuple[float, float, float]
) -> tuple[list[float], list[list[float]], list[float], float] | None:
    """Three points certainly spanning a plane: centre, axes (columns), 2 semi-axes, max g.

    The closed form of n = d + 1 = 3 in the plane of the triangle, with no LAPACK: the in-plane
    scatter [[a, b], [b, c]] has eigenvalues lambda_1 = (a + c) / 2 + sqrt(((a - c) / 2)^2 + b^2)
    and lambda_2 = det / lambda_1 with det = |u x v|^2 / 3 for the edges u, v (Cauchy-Binet, free
    of cancellation), and eigenvectors at angle atan2(2b, a - c) / 2. Three centred points have a
    third singular value at rounding level, always below :func:`_hull_rows`' floor, so the rank
    is 2 once sigma_2 / sigma_1 >= 1e-2 and sigma_2 clears that floor (checked). None unless
    certified.
    """
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = rows
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    nn = nx * nx + ny * ny + nz * nz
    uu = ux * ux + uy * uy + uz * uz
    if not (nn > 0.0 and uu > 0.0):
        return None
    centroid, w = _centred_twice(rows, sums)
    ru, rn = 1.0 / math.sqrt(uu), 1.0 / math.sqrt(nn)
    e1 = [ux * ru, uy * ru, uz * ru]
    nrm = [nx * rn, ny * rn, nz * rn]
    e2 = [
        nrm[1] * e1[2] - nrm[2] * e1[1],
        nrm[2] * e1[0] - nrm[0] * e1[2],
        nrm[0] * e1[1] - nrm[1] * e1[0],
    ]
    st = [(x * e1[0] + y * e1[1] + z * e1[2], x * e2[0] + y * e2[1] + z * e2[2]) for x, y, z in w]
    a = b = c = 0.0
    for s_, t_ in st:
        a += s_ * s_
        b += s_ * t_
        c += t_ * t_
    tr = a + c
    det = nn / 3.0
    cx_, cy_, cz_ = centroid
    floor = _ROUNDOFF_FACTOR * _EPS * (math.sqrt(cx_ * cx_ + cy_ * cy_ + cz_ * cz_) + math.sqrt(tr))
    # lambda_2 / lambda_1 >= det / tr^2; sigma_2 >= sqrt(det / tr).
    if not (det > _CERTAIN_EIGEN * tr * tr and det > 1e6 * 3.0 * tr * floor * floor):
        return None
    half = 0.5 * (a - c)
    lam1 = 0.5 * tr + math.sqrt(half * half + b * b)
    lam2 = det / lam1
    theta = 0.5 * math.atan2(b, half)
    co, si = math.cos(theta), math.sin(theta)
    g_max = 0.0
    for s_, t_ in st:
        p_, r_ = co * s_ + si * t_, co * t_ - si * s_
        g = 3.0 * (p_ * p_ / lam1 + r_ * r_ / lam2)
        if g > g_max:
            g_max = g
    v1 = [co * e1[i] + si * e2[i] for i in range(3)]
    v2 = [co * e2[i] - si * e1[i] for i in range(3)]
    k = g_max / 3.0
    return centroid, [v1, v2, nrm], [math.sqrt(k * lam1), math.sqrt(k * lam2)], g_max


def _fit_five(
    rows: list[list[float]],
    sums: tuple[float, float, float],
    target: float,
    previous: EllipsoidFit | None,
) -> tuple[list[float], list[list[float]], list[float], list[float], float] | None:
    """Five points certainly spanning 3-D: centre, axes (columns), semi-axes, weights, max g.

    The common case of a hand (n = d + 2 = 5) without the hull SVD: the Cholesky factor L of the
    scatter matrix C = sum w w^T of the centred points w certifies the rank (lambda_min /
    lambda_max >= det C / tr(C)^3 > _CERTAIN_3D) and gives the leverages |L^-1 w_i|^2 = |U_i|^2
    of :func:`_direct_weights`. With c = sum u w and the weighted scatter S = sum u (w - c)(w -
    c)^T, g_i = |L_S^-1 (w_i - c)|^2, and the ellipsoid has the eigenvectors of S as axes and
    sqrt(g_max lambda) as semi-axes: from a LAPACK eigen-decomposition of S when it is well
    conditioned (:data:`_CERTAIN_EIGEN`), else from the SVD of the weighted points
    diag(sqrt(u)) (w - c), whose singular values are accurate relative to their own size. None
    when not certified or the weights miss ``target`` (max g): the general path handles those.
    """
    centroid, w = _centred_twice(rows, sums)
    chol = _certified_cholesky(w, centroid, _CERTAIN_3D)
    if chol is None:
        return None
    hint = None
    if previous is not None and previous.rank == 3 and previous.weights.shape == (5,):
        hint = _plain(previous)[2]
    u = _direct_weights(_leverages(w, chol), 3, hint)
    if u is None:
        return None
    m0 = m1 = m2 = 0.0
    for (x, y, z), v in zip(w, u, strict=True):
        m0 += v * x
        m1 += v * y
        m2 += v * z
    d = [[x - m0, y - m1, z - m2] for x, y, z in w]
    s00 = s01 = s02 = s11 = s12 = s22 = 0.0
    for (x, y, z), v in zip(d, u, strict=True):
        vx, vy = v * x, v * y
        s00 += vx * x
        s01 += vx * y
        s02 += vx * z
        s11 += vy * y
        s12 += vy * z
        s22 += v * z * z
    low = _cholesky3(s00, s01, s02, s11, s12, s22)
    if low is None:
        return None
    l00, l10, l11, l20, l21, l22 = low
    g_max = _max_whitened(low, d)
    if not g_max <= target:
        return None
    centre = [centroid[0] + m0, centroid[1] + m1, centroid[2] + m2]
    tr = s00 + s11 + s22
    vol = l00 * l11 * l22
    if vol * vol > _CERTAIN_EIGEN * tr * tr * tr:
        lam, vec, info = _syevd([[s00, s01, s02], [s01, s11, s12], [s02, s12, s22]])
        e0, e1, e2 = lam.tolist()  # ascending
        if info == 0 and e0 > 0.0:
            (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = vec.tolist()  # eigenvectors: columns
            semi = [math.sqrt(g_max * e2), math.sqrt(g_max * e1), math.sqrt(g_max * e0)]
            return centre, [[a2, b2, c2], [a1, b1, c1], [a0, b0, c0]], semi, u, g_max
    root = [math.sqrt(v) for v in u]
    _, sv, vt = _svd([[r * x, r * y, r * z] for (x, y, z), r in zip(d, root, strict=True)])
    s0, s1, s2 = sv.tolist()
    if not s2 > 0.0:  # pragma: no cover - S is positive definite
        return None
    root_g = math.sqrt(g_max)
    return centre, vt.tolist(), [s0 * root_g, s1 * root_g, s2 * root_g], u, g_max


# --------------------------------------------------------------------------------------------
# MVEE
# --------------------------------------------------------------------------------------------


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
    scalar equation, see ``_direct_weights``) or d = 1 (the two extreme points).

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

    Speed: 3-5 points (n = d + 1 or d + 2, a hand's fingertips) run in plain Python floats
    around at most one small LAPACK call, about 10-25 microseconds per fit: when the points
    certainly span d = n - 1 or 3 dimensions (a 3 x 3 Cholesky factor certifies it, with a
    margin of 1e6 over :data:`RANK_TOL`; see ``_certified_cholesky``) the hull SVD is skipped and
    the shape comes from a 3 x 3 eigen-decomposition, kept to sets well enough conditioned for
    it to be accurate to ~1e-12 relative on the thinnest semi-axis (else an SVD is used). Other
    sets take the general path above, in numpy.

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
    rows, sums = _as_rows(points)
    tol = _positive_float(tol, "tol")
    thickness_fraction = _positive_float(thickness_fraction, "thickness_fraction", upper=1.0)
    if previous is not None and not isinstance(previous, EllipsoidFit):
        raise GeometryError(
            f"previous must be an EllipsoidFit or None, got {type(previous).__name__}; pass the "
            "result of the last mvee call"
        )
    n = len(rows)
    if n == 5:
        five = _fit_five(rows, sums, (1.0 + tol) * 3, previous)
        if five is not None:
            centre, cols, semi, weights, g_max = five
            return _finish(rows, centre, cols, semi, 3, 0, weights, g_max, True, previous, 0.0)
    elif n == 4 or n == 3:
        closed = _fit_tetrahedron(rows, sums) if n == 4 else _fit_triangle(rows, sums)
        if closed is not None:
            centre, cols, semi, g_max = closed
            d = n - 1
            return _finish(
                rows,
                centre,
                cols,
                semi,
                d,
                0,
                [1.0 / n] * n,
                g_max,
                g_max <= (1.0 + tol) * d,
                previous,
                thickness_fraction,
            )
    centroid, white, sigma, vt, d = _hull_rows(rows, sums, RANK_TOL)

    if d == 0:
        semi = np.full(3, DEGENERATE_RADIUS)
        axes = np.eye(3) if previous is None else previous.axes
        return EllipsoidFit(np.array(centroid), semi, axes, 0, 0, np.full(n, 1.0 / n), 0.0, True)

    target = (1.0 + tol) * d
    weights: list[float]
    uniform = _uniform_g(white.tolist(), d) if n <= d + 2 else None
    if n == d + 1 and uniform is not None and uniform[2] <= 1e-15:
        # A simplex: uniform weights are optimal. In whitened coordinates (U: orthonormal columns,
        # orthogonal to 1 but for rounding, whose mean c is negligible here) S = I / n and
        # g_i = n |z_i - c|^2 = d; the ellipsoid is sqrt(g_max / n) diag(sigma) on the basis V.
        c, g = uniform[0], uniform[1]
        g_max = max(g)
        root = math.sqrt(g_max / n)
        semi = [sigma[0] * root, sigma[1] * root, sigma[2] * root][:d]
        t = [sigma[j] * c[j] for j in range(d)] + [0.0] * (3 - d)
        (v00, v01, v02), (v10, v11, v12), (v20, v21, v22) = vt
        centre = [
            centroid[0] + (v00 * t[0] + v10 * t[1] + v20 * t[2]),
            centroid[1] + (v01 * t[0] + v11 * t[1] + v21 * t[2]),
            centroid[2] + (v02 * t[0] + v12 * t[1] + v22 * t[2]),
        ]
        return _finish(
            rows,
            centre,
            vt,
            semi,
            d,
            0,
            [1.0 / n] * n,
            g_max,
            g_max <= target,
            previous,
            thickness_fraction,
        )
    start = moments = None
    z = white.tolist()
    if n == d + 1:
        start = [1.0 / n] * n
    elif n == d + 2 and uniform is not None:
        hint = None
        if previous is not None and previous.rank == d and previous.weights.shape == (n,):
            hint = _plain(previous)[2]
        # The leverages of the lifted points [z_i, 1] are (1 + g_i) / n at uniform weights, and
        # _direct_weights wants them less 1 / n.
        start = _direct_weights([v / n for v in uniform[1]], d, hint)
    if start is not None:
        moments = _moments3(z, start) if d == 3 else _moments(z, start, d)
        if moments is not None and moments[2] > target:
            moments = None
    if moments is not None:
        assert start is not None
        c, chol, g_max = moments
        weights, iterations, converged = start, 0, True
    else:
        x = np.ones((n, d + 1))
        x[:, :d] = white[:, :d]
        solution = _fit_weights(x, tol, previous, start)
        # Q = [[sum u z z^T, c], [c^T, 1]], so S is its Schur complement and
        # max g = max omega - 1.
        shape = _centre_and_cholesky(solution[1])
        if shape is None:
            solution = _uniform_solution(x, tol)
            shape = _centre_and_cholesky(solution[1])
            assert shape is not None
        u_arr, _, w_max, iterations, converged = solution
        weights, converged = u_arr.tolist(), bool(converged)
        c, chol = shape[0].tolist(), shape[1].tolist()
        g_max = w_max - 1.0
    cols, semi, centre = _shape_in_metres(centroid, sigma, vt, d, c, chol, g_max)
    return _finish(
        rows,
        centre,
        cols,
        semi,
        d,
        iterations,
        weights,
        g_max,
        converged,
        previous,
        thickness_fraction,
    )


def _finish(
    rows: list[list[float]],
    centre: list[float],
    cols: list[list[float]],
    semi: list[float],
    d: int,
    iterations: int,
    weights: list[float],
    g_max: float,
    converged: bool,
    previous: EllipsoidFit | None,
    thickness_fraction: float,
) -> EllipsoidFit:
    """Complete the frame and the missing semi-axes, enforce containment, follow ``previous``."""
    # Right-handed frame: the third axis is the cross product of the first two.
    (a0, a1, a2), (b0, b1, b2) = cols[0], cols[1]
    cols = [cols[0], cols[1], [a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0]]
    if d < 3:
        semi = semi + [thickness_fraction * semi[-1]] * (3 - d)
    if previous is not None:
        cols, semi = _match_previous(cols, semi, previous)
    # Mapping back to metres costs about eps * sigma_max / sigma_min of relative accuracy across
    # a thin hull (up to ~2e-7 near RANK_TOL): re-enlarge so the points are inside as evaluated
    # by ellipsoid_contains (the same operations on the final axes), the representation callers
    # actually use.
    excess = _max_mahalanobis(rows, centre, cols, semi)
    if excess > 1.0:
        grow = math.sqrt(excess)
        semi = [semi[0] * grow, semi[1] * grow, semi[2] * grow]
    return EllipsoidFit._fresh(
        centre, semi, cols, d, iterations, weights, g_max / d - 1.0, converged
    )


def _shape_in_metres(
    centroid: list[float],
    sigma: list[float],
    vt: list[list[float]],
    d: int,
    c: list[float],
    chol: list[list[float]],
    g_max: float,
) -> tuple[list[list[float]], list[float], list[float]]:
    """Axes (3 columns, the first d fitted), d semi-axes and centre of the fitted ellipsoid.

    In metres x = centroid + V_d diag(sigma) z, so the ellipsoid is centre + B (unit ball) with
    B = V_d diag(sigma) sqrt(g_max) chol(S). The SVD of that factor, rather than an eigen-
    decomposition of B B^T, keeps thin semi-axes accurate relative to their own size.
    """
    root = math.sqrt(g_max)
    if d == 3:
        (l00, _, _), (l10, l11, _), (l20, l21, l22) = chol
        s0, s1, s2 = sigma
        factor = [
            [s0 * l00 * root, 0.0, 0.0],
            [s1 * l10 * root, s1 * l11 * root, 0.0],
            [s2 * l20 * root, s2 * l21 * root, s2 * l22 * root],
        ]
        rot, semi_arr, _ = _svd(factor)
        (r00, r01, _), (r10, r11, _), (r20, r21, _) = rot.tolist()
        (v00, v01, v02), (v10, v11, v12), (v20, v21, v22) = vt
        cols = [
            [
                v00 * r00 + v10 * r10 + v20 * r20,
                v01 * r00 + v11 * r10 + v21 * r20,
                v02 * r00 + v12 * r10 + v22 * r20,
            ],
            [
                v00 * r01 + v10 * r11 + v20 * r21,
                v01 * r01 + v11 * r11 + v21 * r21,
                v02 * r01 + v12 * r11 + v22 * r21,
            ],
            vt[2],  # replaced by the cross product of the first two
        ]
        t0, t1, t2 = s0 * c[0], s1 * c[1], s2 * c[2]
        offset = (
            v00 * t0 + v10 * t1 + v20 * t2,
            v01 * t0 + v11 * t1 + v21 * t2,
            v02 * t0 + v12 * t1 + v22 * t2,
        )
        centre = [centroid[0] + offset[0], centroid[1] + offset[1], centroid[2] + offset[2]]
        return cols, semi_arr.tolist(), centre
    factor = [[sigma[i] * chol[i][j] * root for j in range(d)] for i in range(d)]
    if d == 1:
        rot_list, semi = [[1.0]], [factor[0][0]]
    else:
        rot, semi_arr, _ = _svd(factor)
        rot_list, semi = rot.tolist(), semi_arr.tolist()
    cols = [
        [sum(vt[j][r] * rot_list[j][i] for j in range(d)) for r in range(3)] for i in range(d)
    ] + vt[d:]
    offset = [sum(vt[j][r] * (sigma[j] * c[j]) for j in range(d)) for r in range(3)]
    centre = [centroid[r] + offset[r] for r in range(3)]
    return cols, semi, centre


def _max_mahalanobis(
    rows: list[list[float]], centre: list[float], cols: list[list[float]], semi: list[float]
) -> float:
    """max_i |diag(semi)^-1 axes^T (p_i - centre)|^2, with the operations of
    :func:`ellipsoid_contains` in the same order (so with the same result)."""
    ex, ey, ez = centre
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = cols
    s0, s1, s2 = semi
    worst = 0.0
    for x, y, z in rows:
        dx, dy, dz = x - ex, y - ey, z - ez
        la = (dx * a0 + dy * a1 + dz * a2) / s0
        lb = (dx * b0 + dy * b1 + dz * b2) / s1
        lc = (dx * c0 + dy * c1 + dz * c2) / s2
        v = la * la + lb * lb + lc * lc
        if v > worst:
            worst = v
    return worst
