"""Compiled core of the minimum-volume enclosing ellipsoid: hull, dual weights, shape, continuity.

:func:`synergy_kin.objects.mvee` validates its input and wraps the result; everything numeric
runs here, compiled by numba (``cache=True``: the first call in a fresh checkout compiles and
stores the machine code under ``__pycache__``, later processes load it). At a hand's 3-20 points
the cost of an interpreted version is its per-operation overhead, not its arithmetic: compiled, a
fit of 4-5 fingertips takes a few microseconds, which a control loop can pay at every step.

Method (documented in full on :func:`synergy_kin.objects.mvee`): the points are reduced to their
affine hull of dimension d by an SVD and whitened there; the dual problem
``max log det sum_i u_i [z_i; 1][z_i; 1]^T`` over weights u on the simplex is solved in closed form
for n = d + 1, from one scalar equation for n = d + 2 (:func:`direct_weights`), otherwise by an
active-set Newton method (:func:`solve_dual`) warm started from the previous step's weights. The
shape comes from an SVD of the whitened Cholesky factor, the axes are matched to the previous
fit's (:func:`match_previous`) and the ellipsoid is enlarged, if rounding requires, to contain
every point as :func:`synergy_kin.objects.ellipsoid_contains` evaluates it.

Arrays follow one layout: points (n, 3); axes (3, 3) with the axes as columns.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from synergy_kin._kernels.layout import AXES, CENTER, SEMI_AXES, WEIGHTS
from synergy_kin._kernels.linalg import EPS, svd_columns

__all__ = ["hull", "fit", "direct_weights", "solve_dual", "match_previous"]

# Singular values below this many units of rounding of the coordinates are treated as zero even
# when the relative rank tolerance would keep them: centring alone perturbs each coordinate by
# ~eps * |p|.
_ROUNDOFF_FACTOR = 100.0
# Relative Tikhonov term on the Newton Hessian: it is singular when the support holds duplicate or
# symmetric points (e.g. a cube's vertices), where log det is flat along the null space anyway.
_HESSIAN_REG = 1e-12
_ARMIJO = 1e-4
_ROOT_ITERATIONS = 80
# A row of |dots| whose largest entry exceeds the others by this factor decides its slot alone.
_DOMINANCE = 1.0 + 1e-6
# The six permutations of three axes, in itertools.permutations order (ties go to the first).
_PERMUTATIONS = np.array(
    [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]], dtype=np.int64
)

# Status of solve_dual: the starting weights do not span the hull (Q singular).
_SINGULAR = -1


@njit(cache=True)
def hull(
    points: np.ndarray, rank_tol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:  # numba returns a tuple
    """SVD of the centred points: centroid (3,), whitened coordinates U (n, 3), singular values
    (3,), right basis ``vt`` (3, 3; row i is the i-th direction) and the rank."""
    n = points.shape[0]
    centroid = np.zeros(3)
    for i in range(n):
        for k in range(3):
            centroid[k] += points[i, k]
    centroid /= n
    # Zero rows change neither the singular values nor V, and give a full 3 x 3 V when n < 3.
    centred = np.zeros((max(n, 3), 3))
    for i in range(n):
        for k in range(3):
            centred[i, k] = points[i, k] - centroid[k]
    u, s, vt = svd_columns(centred)
    # |p| <= |centroid| + s[0] bounds the coordinates whose rounding sets the noise floor.
    scale = math.sqrt(centroid[0] ** 2 + centroid[1] ** 2 + centroid[2] ** 2) + s[0]
    threshold = max(rank_tol * s[0], _ROUNDOFF_FACTOR * EPS * scale * math.sqrt(n))
    rank = 0
    for k in range(3):
        if s[k] > threshold:
            rank += 1
    return centroid, u[:n].copy(), s, vt, rank


@njit(cache=True)
def _uniform_g(z: np.ndarray, d: int):
    """Mean c, every g_i and n |c|^2 at uniform weights, for whitened z (rows of U); ok flag.

    U has orthonormal columns, so sum z z^T / n = I / n and S = I / n - c c^T, whose inverse
    (Sherman-Morrison) gives ``g_i = n |w_i|^2 + n^2 (w_i . c)^2 / (1 - n |c|^2)``, w_i = z_i - c.
    c is rounding (the columns of U are orthogonal to 1) but not negligible in a thin direction,
    where U amplifies the rounding of the centring by sigma_max / sigma.
    """
    n = z.shape[0]
    c = np.zeros(d)
    for i in range(n):
        for k in range(d):
            c[k] += z[i, k]
    c /= n
    cc = 0.0
    for k in range(d):
        cc += c[k] * c[k]
    g = np.zeros(n)
    den = 1.0 - n * cc
    if not den > 0.0:
        return c, g, n * cc, False
    kk = n * n / den
    for i in range(n):
        ww = 0.0
        t = 0.0
        for k in range(d):
            w = z[i, k] - c[k]
            ww += w * w
            t += w * c[k]
        g[i] = n * ww + kk * t * t
    return c, g, n * cc, True


@njit(cache=True)
def direct_weights(
    lev: np.ndarray, d: int, hint: np.ndarray, has_hint: bool
) -> tuple[np.ndarray, bool]:
    """Optimal dual weights of n = d + 2 whitened points spanning d dimensions, and an ok flag.

    ``lev`` holds the leverages ``|z_i|^2`` (``g_i / n`` at uniform weights). The whitened
    points z_i (rows of U, orthonormal columns orthogonal to 1) have a single affine
    dependency lambda (sum lambda_i z_i = 0, sum lambda_i = 0); I - 1 1^T / n - U U^T projects
    onto it, so ``a_i = lambda_i^2 / |lambda|^2 = 1 - 1/n - |z_i|^2``. By Cauchy-Binet
    det(sum u_i x_i x_i^T), x_i = [z_i; 1], is proportional to ``prod(u) * sum_i a_i / u_i``
    (the minor without row i is proportional to lambda_i). With m = d + 1 and A = sum a_i / u_i,
    its stationary points on the simplex solve ``m A u_i^2 - A u_i + a_i = 0``:
    ``u_i = (1 +- sqrt(1 - 4 m a_i / A)) / (2 m)``.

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
    u_k when ``has_hint`` (``hint``: the previous weights). The caller verifies the result
    (max g) as it would any start.
    """
    n = d + 2
    m = d + 1
    base = 1.0 - 1.0 / n
    a = np.empty(n)
    for i in range(n):
        a[i] = base - lev[i]
    k = 0
    for i in range(1, n):
        if a[i] > a[k]:
            k = i
    ak = a[k]
    u = np.zeros(n)
    if not ak > 0.0:
        return u, False
    rest = 0.0
    for i in range(n):
        rest += a[i]
    if ak >= rest - ak:
        u[:] = 1.0 / m
        u[k] = 0.0
        return u, True
    # b_j <= 1 keeps the square roots real; a rounding-negative a_j is clipped to 0.
    b = np.empty(n - 1)
    sum_b = 0.0
    j = 0
    for i in range(n):
        if i != k:
            b[j] = max(a[i], 0.0) / ak
            sum_b += b[j]
            j += 1
    lo, hi = -1.0, 1.0
    tau = 2.0 * m * hint[k] - 1.0 if has_hint else 1.0 - 2.0 / sum_b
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
    total = 0.0
    j = 0
    for i in range(n):
        if i == k:
            u[i] = 1.0 + tau
        else:
            u[i] = 1.0 + math.sqrt(1.0 - w * b[j])
            j += 1
        total += u[i]
    return u / total, True


@njit(cache=True)
def _moments(z: np.ndarray, u: np.ndarray, d: int):
    """c = sum u z, the Cholesky factor L of S = sum u z z^T - c c^T and the largest
    g_i = (z_i - c)^T S^-1 (z_i - c), for weights summing to 1; ok flag (False unless S > 0)."""
    n = z.shape[0]
    c = np.zeros(d)
    s = np.zeros((d, d))
    for r in range(n):
        for i in range(d):
            a = u[r] * z[r, i]
            c[i] += a
            for j in range(i + 1):
                s[i, j] += a * z[r, j]
    low = np.zeros((d, d))
    for j in range(d):
        acc = 0.0
        for k in range(j):
            acc += low[j, k] * low[j, k]
        v = s[j, j] - c[j] * c[j] - acc
        if not v > 0.0:
            return c, low, 0.0, False
        low[j, j] = math.sqrt(v)
        for i in range(j + 1, d):
            acc = 0.0
            for k in range(j):
                acc += low[i, k] * low[j, k]
            low[i, j] = (s[i, j] - c[i] * c[j] - acc) / low[j, j]
    g_max = 0.0
    y = np.zeros(d)
    for r in range(n):
        g = 0.0
        for i in range(d):
            acc = 0.0
            for k in range(i):
                acc += low[i, k] * y[k]
            y[i] = (z[r, i] - c[i] - acc) / low[i, i]
            g += y[i] * y[i]
        g_max = max(g_max, g)
    return c, low, g_max, True


@njit(cache=True)
def _lifted_moment(x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Q = X^T diag(u) X."""
    n, m = x.shape
    q = np.zeros((m, m))
    for r in range(n):
        for i in range(m):
            a = u[r] * x[r, i]
            for j in range(m):
                q[i, j] += a * x[r, j]
    return q


@njit(cache=True)
def _logdet(q: np.ndarray) -> float:
    sign, value = np.linalg.slogdet(q)
    return value if sign > 0.0 else -math.inf


@njit(cache=True)
def _newton_step(x, u, q, active, uw, du, slope):
    """Step u[active] += t du, t <= 1, keeping u >= 0 and increasing log det; returns u, Q."""
    delta = math.sqrt(max(slope, 0.0))
    safe = 0.5 / delta if delta > 0.5 else 1.0
    damped = 1.0 / (1.0 + delta)
    t, block = 1.0, -1
    best = math.inf
    for i in range(du.shape[0]):
        if du[i] < 0.0:
            ratio = uw[i] / -du[i]
            if ratio < best:
                best, block = ratio, i
    if best <= 1.0:
        t = best
    else:
        block = -1
    phi = math.nan
    have_phi = False
    idx = np.nonzero(active)[0]
    while True:
        new = uw + t * du
        if block >= 0:
            # The blocking point leaves the support exactly, not as a rounding residue.
            new[block] = 0.0
        new = np.maximum(new, 0.0)
        trial = u.copy()
        trial[idx] = new / new.sum()
        q_new = _lifted_moment(x, trial)
        if t <= safe or t <= damped:
            return trial, q_new
        if not have_phi:
            phi, have_phi = _logdet(q), True
        if _logdet(q_new) >= phi + _ARMIJO * t * slope:
            return trial, q_new
        t, block = max(0.5 * t, damped), -1


@njit(cache=True)
def solve_dual(
    x: np.ndarray, u0: np.ndarray, tol: float, max_iter: int
) -> tuple[np.ndarray, np.ndarray, float, int, bool]:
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
    u, Q, max omega, iterations (or ``_SINGULAR`` when the start does not span the hull),
    converged
    """
    n, m = x.shape
    target = (1.0 + tol) * (m - 1) + 1.0
    reg = _HESSIAN_REG * m * m
    u = u0.copy()
    active = u > 0.0
    if np.count_nonzero(active) == m:
        u[active] = 1.0 / m
    q = _lifted_moment(x, u)
    for it in range(max_iter + 1):
        try:
            y = x @ np.linalg.inv(q)
        except Exception:  # numba raises LinAlgError for a singular Q
            return u, q, math.nan, _SINGULAR, False
        omega = np.sum(y * x, axis=1)
        j = int(np.argmax(omega))
        w_max = omega[j]
        if not math.isfinite(w_max) or omega.min() < 1.0 - 1e-6:
            # omega_i >= 1 holds for any positive definite Q: a violation means Q is singular.
            return u, q, math.nan, _SINGULAR, False
        if w_max <= target or it == max_iter:
            return u, q, w_max, it, w_max <= target
        adding = not active[j]
        active[j] = True
        idx = np.nonzero(active)[0]
        k = idx.shape[0]
        uw, omega_w = u[idx], omega[idx]
        h = y[idx] @ x[idx].T
        h = h * h
        for i in range(k):
            h[i, i] += reg
        try:
            zz = np.linalg.solve(h, np.ones(k))
        except Exception:
            return u, q, math.nan, _SINGULAR, False
        du = uw - zz / zz.sum()
        slot = 0
        for i in range(k):
            if idx[i] == j:
                slot = i
        if adding and du[slot] <= 0.0:
            # Khachiyan's exact line search toward the vertex e_j: log det rises as omega_j > m.
            alpha = (w_max - m) / (m * (w_max - 1.0))
            u *= 1.0 - alpha
            u[j] += alpha
            q = _lifted_moment(x, u)
            continue
        u, q = _newton_step(x, u, q, active, uw, du, float(np.dot(omega_w, du)))
        active = u > 0.0
        if np.count_nonzero(active) == m:
            u[active] = 1.0 / m
            q = _lifted_moment(x, u)
    return u, q, math.nan, _SINGULAR, False  # unreachable: the loop returns at max_iter


@njit(cache=True)
def _cold_start(z: np.ndarray) -> np.ndarray:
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
    spanned = np.zeros((d, d))
    for axis in range(d):
        direction = np.zeros(d)
        direction[axis] = 1.0
        for b in range(axis):
            direction -= np.dot(direction, spanned[b]) * spanned[b]
        proj = z @ direction
        hi, lo = int(np.argmax(proj)), int(np.argmin(proj))
        u[hi] = u[lo] = 1.0
        diff = z[hi] - z[lo]
        for b in range(axis):
            diff -= np.dot(diff, spanned[b]) * spanned[b]
        spanned[axis] = diff / np.linalg.norm(diff)
    return u / u.sum()


@njit(cache=True)
def _fit_weights(x, tol, max_iter, start, has_start, prev_weights, prev_ok):
    """Solve the dual from ``start``, else the previous weights if usable, else a cold start,
    else (unconverged) uniform weights."""
    n, m = x.shape
    if has_start:
        u, q, w_max, it, ok = solve_dual(x, start, tol, max_iter)
        if it != _SINGULAR:
            return u, q, w_max, it, ok
    if prev_ok:
        total = prev_weights.sum()
        if math.isfinite(total) and total > 0.0 and prev_weights.min() >= 0.0:
            u, q, w_max, it, ok = solve_dual(x, prev_weights / total, tol, max_iter)
            if it != _SINGULAR:
                return u, q, w_max, it, ok  # else the previous support no longer spans the hull
    u, q, w_max, it, ok = solve_dual(x, _cold_start(x[:, :-1].copy()), tol, max_iter)
    if it != _SINGULAR:
        return u, q, w_max, it, ok
    # Whitened coordinates are orthonormal and centred, so uniform weights give a perfectly
    # conditioned Q = diag(1/n, ..., 1/n, 1); only rounding on a pathological start gets here.
    u, q, w_max, _, _ = solve_dual(x, np.full(n, 1.0 / n), tol, 0)
    return u, q, w_max, 0, False


@njit(cache=True)
def _centre_and_cholesky(q: np.ndarray, d: int) -> tuple[np.ndarray, np.ndarray, bool]:
    """Whitened centre c and Cholesky factor of S = Q_zz - c c^T (the Schur complement of
    Q = [[sum u z z^T, c], [c^T, 1]], so max g = max omega - 1); ok False unless S > 0."""
    c = q[:d, d].copy()
    try:
        chol = np.ascontiguousarray(np.linalg.cholesky(q[:d, :d] - np.outer(c, c)))
    except Exception:  # numba raises LinAlgError when not definite
        return c, np.zeros((d, d)), False
    return c, chol, True


@njit(cache=True)
def _shape(centroid, sigma, vt, d, c, chol, g_max):
    """Axes (3 x 3, columns; the first d fitted, the third to be completed), d semi-axes and the
    centre of the fitted ellipsoid in metres.

    In metres x = centroid + V_d diag(sigma) z, so the ellipsoid is centre + B (unit ball) with
    B = V_d diag(sigma) sqrt(g_max) chol(S). The SVD of that factor, rather than an eigen-
    decomposition of B B^T, keeps thin semi-axes accurate relative to their own size.
    """
    root = math.sqrt(g_max)
    factor = np.zeros((d, d))
    for i in range(d):
        for j in range(i + 1):
            factor[i, j] = sigma[i] * chol[i, j] * root
    if d == 1:
        rot = np.ones((1, 1))
        semi = np.array([factor[0, 0]])
    else:
        rot, semi, _ = svd_columns(factor)
    axes = np.zeros((3, 3))
    for i in range(3):
        for r in range(3):
            if i < d:
                acc = 0.0
                for j in range(d):
                    acc += vt[j, r] * rot[j, i]
                axes[r, i] = acc
            else:
                axes[r, i] = vt[i, r]
    return axes, semi, _centre_in_metres(centroid, sigma, vt, d, c)


@njit(cache=True)
def _centre_in_metres(centroid, sigma, vt, d, c):
    """The whitened centre c back in metres: centroid + V_d diag(sigma) c."""
    centre = centroid.copy()
    for r in range(3):
        acc = 0.0
        for j in range(d):
            acc += vt[j, r] * (sigma[j] * c[j])
        centre[r] = centroid[r] + acc
    return centre


@njit(cache=True)
def _rank_order(semi: np.ndarray):
    """Rank of each entry in descending order: where axis i of a fit would sit once sorted.

    Fits are made with sorted semi-axes and then permuted to follow the previous fit, so a
    previous fit's slot i most likely matches the new axis of the same rank.
    """
    a, b, c = semi[0], semi[1], semi[2]
    ra = int(b > a) + int(c > a)
    rb = int(a >= b) + int(c > b)
    rc = int(a >= c) + int(b >= c)
    if ra == rb or ra == rc or rb == rc:  # only for NaN
        return 0, 1, 2
    return ra, rb, rc


@njit(cache=True)
def _dot_cols(a: np.ndarray, i: int, b: np.ndarray, k: int) -> float:
    return a[0, i] * b[0, k] + a[1, i] * b[1, k] + a[2, i] * b[2, k]


@njit(cache=True)
def _dominant_permutation(dots: np.ndarray):
    """The permutation taking each row's clearly largest |entry|, if those are distinct columns
    (it then beats every other permutation term by term); ok flag."""
    perm = np.zeros(3, dtype=np.int64)
    largest = np.zeros(3)
    for row in range(3):
        a, b, c = abs(dots[row, 0]), abs(dots[row, 1]), abs(dots[row, 2])
        if a > b and a > c:
            j, top, second = 0, a, max(b, c)
        elif b > c:
            j, top, second = 1, b, max(a, c)
        else:
            j, top, second = 2, c, max(a, b)
        if not top > _DOMINANCE * second:
            return perm, False
        perm[row] = j
        largest[row] = top
    # The margins must also stand out of the rounding of the three-term sums being compared.
    if perm[0] == perm[1] or perm[0] == perm[2] or perm[1] == perm[2]:
        return perm, False
    if largest.min() < 1e-6 * largest.max():
        return perm, False
    return perm, True


@njit(cache=True)
def match_previous(
    axes: np.ndarray, semi: np.ndarray, prev_axes: np.ndarray, prev_semi: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Reorder and sign-flip the columns of the rotation ``axes`` so that axis i follows
    ``prev_axes[:, i]``; returns the new axes and semi-axes.

    The rank order of the previous semi-axes is the likely permutation and is tried first: the
    new axes are orthonormal, so previous axis p_i has ``|p_i . a_k|^2 <= |p_i|^2 - (p_i .
    a_guess)^2`` for the other k, and when that puts every other entry of each row well below the
    guessed one (dot^2 > 0.6 |p_i|^2) the guess is what the full search would pick. Otherwise
    each new axis takes the slot of the previous axis it is most aligned with: the best of the 6
    permutations by total |dot|.
    """
    o0, o1, o2 = _rank_order(prev_semi)
    perm = np.array([o0, o1, o2], dtype=np.int64)
    signed = np.zeros(3)
    guessed = True
    for slot in range(3):
        signed[slot] = _dot_cols(prev_axes, slot, axes, perm[slot])
        norm2 = _dot_cols(prev_axes, slot, prev_axes, slot)
        if not signed[slot] * signed[slot] > 0.6 * norm2:
            guessed = False
    if guessed:
        big = np.abs(signed).max()
        if np.abs(signed).min() < 1e-6 * big:
            guessed = False
    if not guessed:
        dots = np.zeros((3, 3))  # dots[i, k]: previous axis i . new axis k
        for i in range(3):
            for k in range(3):
                dots[i, k] = _dot_cols(prev_axes, i, axes, k)
        perm, dominant = _dominant_permutation(dots)
        if not dominant:
            best = -1.0
            for p in range(6):
                cand = _PERMUTATIONS[p]
                score = abs(dots[0, cand[0]]) + abs(dots[1, cand[1]]) + abs(dots[2, cand[2]])
                if score > best:
                    best, perm = score, cand.copy()
        for slot in range(3):
            signed[slot] = dots[slot, perm[slot]]
    out = np.empty((3, 3))
    out_semi = np.empty(3)
    flips = 0
    for slot in range(3):
        sign = 1.0
        if signed[slot] < 0.0:
            sign = -1.0
            flips += 1
        for r in range(3):
            out[r, slot] = sign * axes[r, perm[slot]]
        out_semi[slot] = semi[perm[slot]]
    # det(out) = sign(permutation) (-1)^flips det(axes), and det(axes) = +1.
    if (flips + int(perm[1] != (perm[0] + 1) % 3)) % 2:
        # Only possible after a jump of more than 90 degrees between two fits: give up the sign of
        # the least aligned axis rather than handedness.
        worst = int(np.argmin(np.abs(signed)))
        for r in range(3):
            out[r, worst] = -out[r, worst]
    return out, out_semi


@njit(cache=True)
def _max_mahalanobis(points: np.ndarray, centre: np.ndarray, axes: np.ndarray, semi) -> float:
    """max_i |diag(semi)^-1 axes^T (p_i - centre)|^2, with the operations of
    :func:`synergy_kin.objects.ellipsoid_contains` in the same order (so with the same
    result)."""
    worst = 0.0
    for i in range(points.shape[0]):
        dx = points[i, 0] - centre[0]
        dy = points[i, 1] - centre[1]
        dz = points[i, 2] - centre[2]
        la = (dx * axes[0, 0] + dy * axes[1, 0] + dz * axes[2, 0]) / semi[0]
        lb = (dx * axes[0, 1] + dy * axes[1, 1] + dz * axes[2, 1]) / semi[1]
        lc = (dx * axes[0, 2] + dy * axes[1, 2] + dz * axes[2, 2]) / semi[2]
        v = la * la + lb * lb + lc * lc
        if v > worst:
            worst = v
    return worst


@njit(cache=True)
def fit(
    points: np.ndarray,
    tol: float,
    rank_tol: float,
    thickness_fraction: float,
    degenerate_radius: float,
    max_iter: int,
    prev_axes: np.ndarray,
    prev_semi: np.ndarray,
    prev_weights: np.ndarray,
    prev_rank: int,
    has_prev: bool,
    out: np.ndarray,
) -> tuple[int, int, float, bool]:
    """The MVEE of ``points`` (n, 3), finite, n >= 1; see :func:`synergy_kin.objects.mvee`.

    ``prev_*`` describe the previous step's fit when ``has_prev``. Writes ``out``, the fit buffer
    of :mod:`synergy_kin._kernels.layout` (centre, semi-axes, axes, weights); returns
    ``(rank, iterations, gap, converged)``.
    """
    n = points.shape[0]
    centroid, white, sigma, vt, d = hull(points, rank_tol)
    weights = np.full(n, 1.0 / n)
    if d == 0:
        out[CENTER : CENTER + 3] = centroid
        out[SEMI_AXES : SEMI_AXES + 3] = degenerate_radius
        out[AXES : AXES + 9] = (prev_axes if has_prev else np.eye(3)).ravel()
        out[WEIGHTS:] = weights
        return 0, 0, 0.0, True
    target = (1.0 + tol) * d
    iterations = 0
    converged = True
    uniform_ok = False
    uc, ug, ncc = np.zeros(d), np.zeros(n), 0.0
    if n <= d + 2:
        uc, ug, ncc, uniform_ok = _uniform_g(white, d)
    if n == d + 1 and uniform_ok and ncc <= 1e-15:
        # A simplex: uniform weights are optimal. In whitened coordinates (U: orthonormal columns,
        # orthogonal to 1 but for rounding, whose mean c is negligible here) S = I / n and
        # g_i = n |z_i - c|^2 = d; the ellipsoid is sqrt(g_max / n) diag(sigma) on the basis V.
        g_max = ug.max()
        root = math.sqrt(g_max / n)
        semi = sigma[:d] * root
        axes = np.ascontiguousarray(vt.T)
        centre = _centre_in_metres(centroid, sigma, vt, d, uc)
        converged = g_max <= target
    else:
        start = np.zeros(n)
        has_start = False
        if n == d + 1:
            start[:] = 1.0 / n
            has_start = True
        elif n == d + 2 and uniform_ok:
            hint_ok = has_prev and prev_rank == d and prev_weights.shape[0] == n
            # The leverages of the lifted points [z_i, 1] are (1 + g_i) / n at uniform weights,
            # and direct_weights wants them less 1 / n.
            start, has_start = direct_weights(ug / n, d, prev_weights, hint_ok)
        direct = False
        if has_start:
            c, chol, g_max, direct = _moments(white, start, d)
            direct = direct and g_max <= target
        if direct:
            weights = start
        else:
            x = np.ones((n, d + 1))
            x[:, :d] = white[:, :d]
            prev_ok = has_prev and prev_rank == d and prev_weights.shape[0] == n
            weights, q, w_max, iterations, converged = _fit_weights(
                x, tol, max_iter, start, has_start, prev_weights, prev_ok
            )
            c, chol, ok = _centre_and_cholesky(q, d)
            if not ok:
                # Whitened coordinates are orthonormal and centred: uniform weights always give
                # a definite S (their Q is diag(1/n, ..., 1/n, 1) but for rounding).
                weights, q, w_max, iterations, converged = solve_dual(
                    x, np.full(n, 1.0 / n), tol, 0
                )
                iterations, converged = 0, False
                c, chol, ok = _centre_and_cholesky(q, d)
            g_max = w_max - 1.0
        axes, semi, centre = _shape(centroid, sigma, vt, d, c, chol, g_max)
    # Right-handed frame: the third axis is the cross product of the first two.
    axes[0, 2] = axes[1, 0] * axes[2, 1] - axes[2, 0] * axes[1, 1]
    axes[1, 2] = axes[2, 0] * axes[0, 1] - axes[0, 0] * axes[2, 1]
    axes[2, 2] = axes[0, 0] * axes[1, 1] - axes[1, 0] * axes[0, 1]
    full = np.empty(3)
    for k in range(3):
        full[k] = semi[k] if k < d else thickness_fraction * semi[d - 1]
    if has_prev:
        axes, full = match_previous(axes, full, prev_axes, prev_semi)
    # Mapping back to metres costs about eps * sigma_max / sigma_min of relative accuracy across
    # a thin hull (up to ~2e-7 near the rank tolerance): re-enlarge so the points are inside as
    # evaluated by ellipsoid_contains, the representation callers actually use.
    excess = _max_mahalanobis(points, centre, axes, full)
    while excess > 1.0:
        # a few ulps beyond sqrt(excess): the rounding of the re-evaluation must not leave a
        # point at 1 + eps (one pass suffices in practice; the loop makes it certain)
        full *= math.sqrt(excess) * (1.0 + 4.0 * EPS)
        excess = _max_mahalanobis(points, centre, axes, full)
    out[CENTER : CENTER + 3] = centre
    out[SEMI_AXES : SEMI_AXES + 3] = full
    out[AXES : AXES + 9] = axes.ravel()
    out[WEIGHTS:] = weights
    return d, iterations, g_max / d - 1.0, converged
