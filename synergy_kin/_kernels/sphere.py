"""Compiled core of the minimum enclosing sphere: Welzl with move-to-front and pivoting.

:func:`synergy_kin.objects.min_enclosing_sphere` and :func:`~synergy_kin.objects.
min_enclosing_sphere_warm` validate their input and call :func:`meb`, compiled by numba
(``cache=True``, as :mod:`synergy_kin._kernels.mvee`).

Points are worked on relative to the first one (circumcentre formulas then carry no large
offsets) and referred to by index: the support of a ball is a sorted array of 1-4 indices, and
every ball is computed from its support in index order, so a ball is a function of its support
set alone (its formulas see the points in one order): a warm start that finds the same support
as a cold run returns the same bits.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.samples import fingertips, readonly

__all__ = ["FEW_POINTS", "meb_few", "meb", "enclosing_ball"]

# Relative slack on squared distances in Welzl's in-ball test: points on the boundary (cospherical
# sets) must not be re-inserted because of rounding, which would create degenerate supports. The
# returned radius is recomputed from the final centre, so containment does not depend on it.
SPHERE_SLACK = 1e-10


@kernel
def _diametral(rel: np.ndarray, a: int | np.int64, b: int | np.int64):
    cx = 0.5 * (rel[a, 0] + rel[b, 0])
    cy = 0.5 * (rel[a, 1] + rel[b, 1])
    cz = 0.5 * (rel[a, 2] + rel[b, 2])
    dx, dy, dz = rel[a, 0] - cx, rel[a, 1] - cy, rel[a, 2] - cz
    return cx, cy, cz, dx * dx + dy * dy + dz * dz


@kernel
def _circumcircle(rel: np.ndarray, a: int, b: int, c: int):
    """Smallest sphere through three points (centre in their plane); ok False if collinear.

    With u = b - a, v = c - a and w = u x v the centre is a + (|u|^2 v x w + |v|^2 w x u) /
    (2 |w|^2).
    """
    ax, ay, az = rel[a, 0], rel[a, 1], rel[a, 2]
    ux, uy, uz = rel[b, 0] - ax, rel[b, 1] - ay, rel[b, 2] - az
    vx, vy, vz = rel[c, 0] - ax, rel[c, 1] - ay, rel[c, 2] - az
    wx, wy, wz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    ww = wx * wx + wy * wy + wz * wz
    uu = ux * ux + uy * uy + uz * uz
    vv = vx * vx + vy * vy + vz * vz
    # sin(angle at a) below 1e-12: the circle is numerically undefined.
    if ww <= 1e-24 * uu * vv or ww == 0.0:
        return 0.0, 0.0, 0.0, 0.0, False
    k = 0.5 / ww
    ox = (uu * (vy * wz - vz * wy) + vv * (wy * uz - wz * uy)) * k
    oy = (uu * (vz * wx - vx * wz) + vv * (wz * ux - wx * uz)) * k
    oz = (uu * (vx * wy - vy * wx) + vv * (wx * uy - wy * ux)) * k
    cx, cy, cz = ax + ox, ay + oy, az + oz
    # Radius from the farthest of the three so that rounding never leaves one outside.
    dx, dy, dz = rel[b, 0] - cx, rel[b, 1] - cy, rel[b, 2] - cz
    ex, ey, ez = rel[c, 0] - cx, rel[c, 1] - cy, rel[c, 2] - cz
    r2 = max(ox * ox + oy * oy + oz * oz, dx * dx + dy * dy + dz * dz, ex * ex + ey * ey + ez * ez)
    return cx, cy, cz, r2, True


@kernel
def _circumsphere(rel: np.ndarray, a: int, b: int, c: int, d: int):
    """Sphere through four points; ok False if they are (numerically) coplanar.

    With u, v, w = b - a, c - a, d - a the centre is a + (|u|^2 v x w + |v|^2 w x u +
    |w|^2 u x v) / (2 u . (v x w)).
    """
    ax, ay, az = rel[a, 0], rel[a, 1], rel[a, 2]
    ux, uy, uz = rel[b, 0] - ax, rel[b, 1] - ay, rel[b, 2] - az
    vx, vy, vz = rel[c, 0] - ax, rel[c, 1] - ay, rel[c, 2] - az
    wx, wy, wz = rel[d, 0] - ax, rel[d, 1] - ay, rel[d, 2] - az
    p0, p1, p2 = vy * wz - vz * wy, vz * wx - vx * wz, vx * wy - vy * wx  # v x w
    q0, q1, q2 = wy * uz - wz * uy, wz * ux - wx * uz, wx * uy - wy * ux  # w x u
    r0, r1, r2 = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx  # u x v
    det = ux * p0 + uy * p1 + uz * p2
    uu = ux * ux + uy * uy + uz * uz
    vv = vx * vx + vy * vy + vz * vz
    ww = wx * wx + wy * wy + wz * wz
    if abs(det) <= 1e-12 * math.sqrt(uu * vv * ww) or det == 0.0:  # squared lengths: >= 0
        return 0.0, 0.0, 0.0, 0.0, False
    k = 0.5 / det
    ox = (uu * p0 + vv * q0 + ww * r0) * k
    oy = (uu * p1 + vv * q1 + ww * r1) * k
    oz = (uu * p2 + vv * q2 + ww * r2) * k
    cx, cy, cz = ax + ox, ay + oy, az + oz
    far = ox * ox + oy * oy + oz * oz
    for p in (b, c, d):
        dx, dy, dz = rel[p, 0] - cx, rel[p, 1] - cy, rel[p, 2] - cz
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > far:
            far = d2
    return cx, cy, cz, far, True


@kernel
def _reach2(rel: np.ndarray, support: np.ndarray, k: int, cx: float, cy: float, cz: float):
    """Largest squared distance from the centre to the k support points."""
    r2 = 0.0
    for s in range(k):
        p = support[s]
        dx, dy, dz = rel[p, 0] - cx, rel[p, 1] - cy, rel[p, 2] - cz
        r2 = max(r2, dx * dx + dy * dy + dz * dz)
    return r2


@kernel
def _small_meb(rel: np.ndarray, support: np.ndarray, k: int):
    """Enclosing ball of <= 4 points from its 2- and 3-point candidates (degenerate supports).

    Each candidate's radius is enlarged to reach every point, so the result always encloses the
    support; it is the exact minimum whenever the minimum is decided by 2 or 3 of the points,
    which is the case for the coplanar or collinear supports that end up here.
    """
    best_x = best_y = best_z = 0.0
    best = math.inf
    for i in range(k):  # pairs, in itertools.combinations order
        for j in range(i + 1, k):
            cx, cy, cz, _ = _diametral(rel, support[i], support[j])
            r2 = _reach2(rel, support, k, cx, cy, cz)
            if r2 < best:
                best_x, best_y, best_z, best = cx, cy, cz, r2
    for i in range(k):  # then triples
        for j in range(i + 1, k):
            for m in range(j + 1, k):
                cx, cy, cz, _, ok = _circumcircle(rel, support[i], support[j], support[m])
                if ok:
                    r2 = _reach2(rel, support, k, cx, cy, cz)
                    if r2 < best:
                        best_x, best_y, best_z, best = cx, cy, cz, r2
    return best_x, best_y, best_z, best


@kernel
def _support_ball(rel: np.ndarray, support: np.ndarray, k: int, r2_max: float):
    if k == 1:
        p = support[0]
        return rel[p, 0], rel[p, 1], rel[p, 2], 0.0
    if k == 2:
        return _diametral(rel, support[0], support[1])
    if k == 3:
        cx, cy, cz, r2, ok = _circumcircle(rel, support[0], support[1], support[2])
    else:
        cx, cy, cz, r2, ok = _circumsphere(rel, support[0], support[1], support[2], support[3])
    # In exact arithmetic every ball Welzl builds is the minimum ball of a subset, hence no
    # larger than the answer (< the diameter bound r2_max); a larger one means a degenerate,
    # rounding-induced support, for which the subset's own enclosing ball is the sensible stand-in.
    if not ok or r2 > r2_max:
        return _small_meb(rel, support, k)
    return cx, cy, cz, r2


@kernel
def _welzl(rel, front, end, first, r2_max):
    """Minimum ball of the points ``front[:end]`` with point ``first`` on its boundary; reorders
    ``front`` (move-to-front).

    Welzl's recursion ``ball(L, S)``: for each point of L outside the ball so far, the ball of
    the points before it with the support grown by it. S holds at most 4 points, so the
    recursion is at most 4 deep; it runs on an explicit stack (numba cannot cache recursive
    functions). Returns the centre, the squared radius and the support (array of 4, count) the
    ball was built from. The caller guarantees that such a ball exists (Welzl's invariant), up
    to rounding.
    """
    # one row per recursion level: the level's point count, next point, support and ball
    ends = np.zeros(4, dtype=np.int64)
    nexts = np.zeros(4, dtype=np.int64)
    supports = np.zeros((4, 4), dtype=np.int64)
    balls = np.zeros((4, 4))  # centre x, y, z, squared radius
    bases = np.zeros((4, 4), dtype=np.int64)  # the support each level's ball was built from
    sizes = np.zeros(4, dtype=np.int64)
    ends[0], supports[0, 0] = end, first
    balls[0, :3] = rel[first]  # a single point: its own ball, radius 0
    bases[0, 0], sizes[0] = first, 1
    level = 0
    while True:
        k = level + 1  # support size at this level
        if k == 4 or nexts[level] >= ends[level]:
            if level == 0:
                return balls[0, 0], balls[0, 1], balls[0, 2], balls[0, 3], bases[0].copy(), sizes[0]
            # return to the parent: its ball is this one, and the point that forced it moves
            # to the front (points that forced a recomputation are tested first next time,
            # which makes the expected work linear; indices after it are unaffected)
            parent = level - 1
            balls[parent] = balls[level]
            bases[parent] = bases[level]
            sizes[parent] = sizes[level]
            i = nexts[parent]
            p = front[i]
            for m in range(i, 0, -1):
                front[m] = front[m - 1]
            front[0] = p
            nexts[parent] = i + 1
            level = parent
            continue
        i = nexts[level]
        p = front[i]
        cx, cy, cz, r2 = balls[level, 0], balls[level, 1], balls[level, 2], balls[level, 3]
        dx, dy, dz = rel[p, 0] - cx, rel[p, 1] - cy, rel[p, 2] - cz
        if dx * dx + dy * dy + dz * dz <= r2 * (1.0 + SPHERE_SLACK):
            nexts[level] = i + 1
            continue
        child = level + 1
        grown = supports[child]
        grown[:k] = supports[level, :k]
        grown[k] = p
        s = k  # insertion sort: supports stay in index order
        while s > 0 and grown[s - 1] > grown[s]:
            grown[s - 1], grown[s] = grown[s], grown[s - 1]
            s -= 1
        cx, cy, cz, r2 = _support_ball(rel, grown, k + 1, r2_max)
        balls[child, 0], balls[child, 1], balls[child, 2], balls[child, 3] = cx, cy, cz, r2
        bases[child] = grown
        sizes[child] = k + 1
        ends[child], nexts[child] = i, 0
        level = child


@kernel
def _farthest(rel: np.ndarray, cx: float, cy: float, cz: float):
    """Largest squared distance from the centre to a point, and that point (the first)."""
    worst, pivot = -1.0, 0
    for p in range(rel.shape[0]):
        dx, dy, dz = rel[p, 0] - cx, rel[p, 1] - cy, rel[p, 2] - cz
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > worst:
            worst, pivot = d2, p
    return worst, pivot


@kernel
def _barycentric_ok(rel: np.ndarray, support: np.ndarray, k: int) -> bool:
    """Whether the circumcentre of 1-4 affinely independent points lies in their convex hull.

    Together with "every point inside", this is the optimality (KKT) condition of the minimum
    enclosing ball: the centre is a convex combination of the boundary points.
    """
    if k <= 2:
        return True  # a point; the midpoint of a segment
    a = rel[support[0]]
    u = rel[support[1]] - a
    v = rel[support[2]] - a
    uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2]
    vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    if k == 3:
        # Circumcentre - a = beta_b u + beta_c v with beta_b ~ vv (uu - uv), beta_c ~ uu (vv - uv)
        # and beta_a ~ uv |u - v|^2 (all over 2 |u x v|^2): non-negative iff no angle is obtuse.
        return uv >= 0.0 and uu >= uv and vv >= uv
    w = rel[support[3]] - a
    ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    vw = np.cross(v, w)
    wu = np.cross(w, u)
    uxv = np.cross(u, v)
    det = u[0] * vw[0] + u[1] * vw[1] + u[2] * vw[2]
    # 2 det (circumcentre - a) = uu vw + vv wu + ww uv = 2 det (beta_b u + beta_c v + beta_d w);
    # dotting with vw, wu, uv (u . vw = v . wu = w . uv = det, the rest 0) isolates each beta.
    off = uu * vw + vv * wu + ww * uxv
    s0 = off[0] * vw[0] + off[1] * vw[1] + off[2] * vw[2]
    s1 = off[0] * wu[0] + off[1] * wu[1] + off[2] * wu[2]
    s2 = off[0] * uxv[0] + off[1] * uxv[1] + off[2] * uxv[2]
    total = 2.0 * det * det
    return min(s0, s1, s2) >= 0.0 and s0 + s1 + s2 <= total


@kernel
def _warm_ball(rel: np.ndarray, support: np.ndarray, k: int, r2_max: float):
    """Centre and largest squared distance of the ball of a hinted support, and whether it is
    the minimum: well defined (affinely independent support), its centre in their convex hull
    and no point outside it by more than Welzl's own in-ball slack."""
    if k >= 3:
        if k == 3:
            cx, cy, cz, r2, ok = _circumcircle(rel, support[0], support[1], support[2])
        else:
            cx, cy, cz, r2, ok = _circumsphere(rel, support[0], support[1], support[2], support[3])
        if not ok or r2 > r2_max or not _barycentric_ok(rel, support, k):
            return 0.0, 0.0, 0.0, 0.0, False
    elif k == 2:
        cx, cy, cz, r2 = _diametral(rel, support[0], support[1])
    else:
        cx, cy, cz, r2 = rel[support[0], 0], rel[support[0], 1], rel[support[0], 2], 0.0
    # The same formulas on the same (index-ordered) support as in Welzl's run: the same bits.
    worst, _ = _farthest(rel, cx, cy, cz)
    if not 0.0 <= worst <= r2 * (1.0 + SPHERE_SLACK):  # NaN (overflowing coordinates) included
        return 0.0, 0.0, 0.0, 0.0, False
    return cx, cy, cz, worst, True


@kernel
def _encloses(rel: np.ndarray, cx: float, cy: float, cz: float, r2: float) -> bool:
    """Whether every point is in the ball, to Welzl's in-ball slack."""
    bound = r2 * (1.0 + SPHERE_SLACK)
    for p in range(rel.shape[0]):
        dx, dy, dz = rel[p, 0] - cx, rel[p, 1] - cy, rel[p, 2] - cz
        if not dx * dx + dy * dy + dz * dz <= bound:
            return False
    return True


@kernel
def _smallest_over_supports(rel: np.ndarray, support: np.ndarray, r2_max: float):
    """The smallest ball, among those through 2, 3 or 4 points (their minimum ball in their
    affine hull, the formulas of Welzl's supports), that encloses every point: the minimum
    enclosing ball, which is such a ball for its support. Writes the support (index order) and
    returns the centre, the squared radius and the support size. For few points only:
    C(n, 2) + C(n, 3) + C(n, 4) candidates."""
    n = rel.shape[0]
    best, bx, by, bz, size = math.inf, 0.0, 0.0, 0.0, 0
    for a in range(n):
        for b in range(a + 1, n):
            cx, cy, cz, r2 = _diametral(rel, a, b)
            if r2 < best and _encloses(rel, cx, cy, cz, r2):
                best, bx, by, bz, size = r2, cx, cy, cz, 2
                support[0], support[1] = a, b
            for c in range(b + 1, n):
                cx, cy, cz, r2, ok = _circumcircle(rel, a, b, c)
                if ok and r2 < best and r2 <= r2_max and _encloses(rel, cx, cy, cz, r2):
                    best, bx, by, bz, size = r2, cx, cy, cz, 3
                    support[0], support[1], support[2] = a, b, c
                for d in range(c + 1, n):
                    cx, cy, cz, r2, ok = _circumsphere(rel, a, b, c, d)
                    if ok and r2 < best and r2 <= r2_max and _encloses(rel, cx, cy, cz, r2):
                        best, bx, by, bz, size = r2, cx, cy, cz, 4
                        support[0], support[1], support[2], support[3] = a, b, c, d
    return bx, by, bz, size


@kernel
def _warm_start(points: np.ndarray, hint: np.ndarray, rel: np.ndarray, support: np.ndarray):
    """Fill ``rel`` (the points relative to the first) and ``support`` (the hint's indices), and
    try the hint: returns the farthest point from the first and its squared distance, the bound
    on a legitimate ball's squared radius, the hint's size (0 when its indices do not fit the
    points), and its ball with whether it is the minimum (:func:`_warm_ball`)."""
    n = points.shape[0]
    # Counters start as np.int64 rather than literal ints: numba would otherwise compile the
    # helpers they are passed to once for the literal and once for int64.
    far2, pivot = 0.0, np.int64(0)
    for i in range(n):
        for c in range(3):
            rel[i, c] = points[i, c] - points[0, c]
        d2 = rel[i, 0] * rel[i, 0] + rel[i, 1] * rel[i, 1] + rel[i, 2] * rel[i, 2]
        if d2 > far2:
            far2, pivot = d2, np.int64(i)
    # (2 * max |p - p0|)^2 bounds the squared diameter, and so any legitimate ball (slack x4).
    r2_max = 16.0 * far2 + 1e-300
    k = hint.shape[0]
    if k > 4 or (k > 0 and hint[k - 1] >= n):  # a support of other points: no warm start
        k = 0
    for s in range(k):
        support[s] = hint[s]
    cx = cy = cz = worst = 0.0
    warm = False
    if k > 0:
        cx, cy, cz, worst, warm = _warm_ball(rel, support, k, r2_max)
    return far2, pivot, r2_max, k, cx, cy, cz, worst, warm


#: Up to this many points :func:`meb_few` enumerates the supports; beyond, :func:`meb` runs
#: Welzl's algorithm (compiled on first need).
FEW_POINTS = 8


@kernel
def meb_few(points: np.ndarray, hint: np.ndarray) -> tuple[np.ndarray, float, np.ndarray, bool]:
    """:func:`meb` for at most :data:`FEW_POINTS` points, by enumerating the supports (exact;
    ~30 candidates for a hand's five fingertips) after the same warm start."""
    n = points.shape[0]
    rel, support = np.empty((n, 3)), np.zeros(4, dtype=np.int64)
    far2, _, r2_max, k, cx, cy, cz, worst, warm = _warm_start(points, hint, rel, support)
    if warm:
        pass
    elif far2 == 0.0:
        cx, cy, cz, worst = 0.0, 0.0, 0.0, 0.0  # all points coincide
        support[0], k = 0, 1
    else:
        cx, cy, cz, k = _smallest_over_supports(rel, support, r2_max)
        worst, _ = _farthest(rel, cx, cy, cz)
    centre = np.empty(3)
    centre[0], centre[1], centre[2] = points[0, 0] + cx, points[0, 1] + cy, points[0, 2] + cz
    radius = math.sqrt(worst) if worst >= 0.0 else math.nan
    return centre, radius, support[:k].copy(), warm


@kernel
def meb(points: np.ndarray, hint: np.ndarray) -> tuple[np.ndarray, float, np.ndarray, bool]:
    """Minimum enclosing ball of ``points`` (n, 3): centre (3,), radius, support (sorted indices)
    and whether the hinted support (sorted distinct indices, 1-4 of them, or empty; ignored when
    its indices do not fit the points) was accepted as it is."""
    n = points.shape[0]
    rel, support = np.empty((n, 3)), np.zeros(4, dtype=np.int64)
    far2, pivot, r2_max, k, cx, cy, cz, worst, warm = _warm_start(points, hint, rel, support)
    if warm:
        pass
    elif far2 == 0.0:
        cx, cy, cz, worst = 0.0, 0.0, 0.0, 0.0  # all points coincide
        support[0], k = 0, 1
    else:
        # Pivoting (Gaertner): the farthest point outside the ball of the list L goes on the
        # boundary of the new ball of L + {it} and to the front of L. Each pivot strictly grows
        # the ball and L never repeats a point, so there are at most n pivots; move-to-front then
        # only ever scans the short list L rather than all n points. The first pivot, the point
        # farthest from p0 (found above), gives the ball on the segment from it to p0.
        front = np.zeros(n + 1, dtype=np.int64)
        front[0], front[1] = pivot, 0
        size = np.int64(2)
        cx, cy, cz, r2 = _diametral(rel, np.int64(0), pivot)
        support[0], support[1], k = 0, pivot, 2
        done = False
        for _ in range(n - 1):
            worst, pivot = _farthest(rel, cx, cy, cz)
            if worst <= r2 * (1.0 + SPHERE_SLACK):
                done = True
                break
            cx, cy, cz, r2, support, k = _welzl(rel, front, size, pivot, r2_max)
            for m in range(size, 0, -1):
                front[m] = front[m - 1]
            front[0] = pivot
            size += 1
        if not done:
            worst, _ = _farthest(rel, cx, cy, cz)
    centre = np.array([points[0, 0] + cx, points[0, 1] + cy, points[0, 2] + cz])
    # worst < 0 only if every distance is NaN (coordinates whose squares overflow).
    radius = math.sqrt(worst) if worst >= 0.0 else math.nan
    return centre, radius, support[:k].copy(), warm


def enclosing_ball(
    points: np.ndarray, hint: np.ndarray
) -> tuple[np.ndarray, float, np.ndarray, bool]:
    """:func:`meb_few` or :func:`meb` by the number of points (so that a hand's few reference
    points never compile Welzl's algorithm): centre, radius, support, whether the hint held."""
    if points.shape[0] <= FEW_POINTS:
        return meb_few(points, hint)
    return meb(points, hint)


# -- the calls a run makes (synergy_kin._kernels.jit.calls)


@calls(meb_few)
def _meb_few_calls() -> Examples:
    """The enclosing sphere of every virtual object (objects/virtual_object.py): 3-5 points
    (n, 3) C-contiguous float64; the hint the layout's read-only empty support, or the previous
    object's (read-only, a ``VirtualObject``'s)."""
    out = []
    for n in (3, 4, 5):
        points = fingertips(n, 10 + n)
        out.append((points, readonly(np.zeros(0, dtype=np.int64))))
        _, _, support, _ = meb_few(points, readonly(np.zeros(0, dtype=np.int64)))
        out.append((points + 1e-3, readonly(support)))
    return out
