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
active-set Newton method (:mod:`synergy_kin._kernels.mvee_dual`) warm started from the previous
step's weights. :func:`fit_direct` is the closed forms alone (a hand's 3-5 fingertips): it reports
when they do not apply, and :func:`fit` (which compiles the Newton method too) then takes over. The
shape comes from an SVD of the whitened Cholesky factor, the axes are matched to the previous
fit's (:func:`match_previous`) and the ellipsoid is enlarged, if rounding requires, to contain
every point as :func:`synergy_kin.objects.ellipsoid_contains` evaluates it.

Arrays follow one layout: points (n, 3); axes (3, 3) with the axes as columns.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.layout import AXES, CENTER, SEMI_AXES, WEIGHTS
from synergy_kin._kernels.linalg import EPS, svd_columns
from synergy_kin._kernels.mvee_axes import match_previous
from synergy_kin._kernels.mvee_dual import centre_and_cholesky, fit_weights, solve_dual
from synergy_kin._kernels.samples import fingertips, readonly

__all__ = ["hull", "direct_weights", "fit_direct", "fit"]

# Singular values below this many units of rounding of the coordinates are treated as zero even
# when the relative rank tolerance would keep them: centring alone perturbs each coordinate by
# ~eps * |p|.
_ROUNDOFF_FACTOR = 100.0
_ROOT_ITERATIONS = 80


@kernel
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
    # (Products, not ``** 2``: Python's power raises on overflow where numba's gives inf.)
    c0, c1, c2 = centroid[0], centroid[1], centroid[2]
    scale = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2) + s[0]
    threshold = max(rank_tol * s[0], _ROUNDOFF_FACTOR * EPS * scale * math.sqrt(n))
    rank = 0
    for k in range(3):
        if s[k] > threshold:
            rank += 1
    return centroid, u[:n].copy(), s, vt, rank


@kernel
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


@kernel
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
            # 1 - w b_j is in [0, 1]: |tau| <= 1 (the bracket) and 0 <= b_j <= 1 (a_k largest)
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
            u[i] = 1.0 + math.sqrt(1.0 - w * b[j])  # in [0, 1], as in the loop
            j += 1
        total += u[i]
    return u / total, True


@kernel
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


@kernel
def _shape(centroid, sigma, vt, d, c, chol, g_max):
    """Axes (3 x 3, columns; the first d fitted, the third to be completed), d semi-axes and the
    centre of the fitted ellipsoid in metres.

    In metres x = centroid + V_d diag(sigma) z, so the ellipsoid is centre + B (unit ball) with
    B = V_d diag(sigma) sqrt(g_max) chol(S). The SVD of that factor, rather than an eigen-
    decomposition of B B^T, keeps thin semi-axes accurate relative to their own size.
    """
    # g_max >= d > 0 at any dual solution (sum_i u_i g_i = d); NaN when the dual was singular,
    # and a NaN shape then says the fit failed (numba's sqrt of a negative, spelled out)
    root = math.sqrt(g_max) if g_max >= 0.0 else math.nan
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


@kernel
def _centre_in_metres(centroid, sigma, vt, d, c):
    """The whitened centre c back in metres: centroid + V_d diag(sigma) c."""
    centre = centroid.copy()
    for r in range(3):
        acc = 0.0
        for j in range(d):
            acc += vt[j, r] * (sigma[j] * c[j])
        centre[r] = centroid[r] + acc
    return centre


@kernel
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


@kernel
def _closed_form(white, sigma, vt, centroid, d, tol, prev_weights, hint_ok):
    """The fit without iterations, when one applies: the simplex (n = d + 1, uniform weights) in
    closed form, else the direct weights of n = d + 2 (:func:`direct_weights`) if they meet the
    tolerance. Returns ``(ok, axes, semi, centre, weights, g_max, converged, start, has_start)``;
    when not ok, ``start``/``has_start`` are the best start found for the iterative solve."""
    n = white.shape[0]
    target = (1.0 + tol) * d
    weights = np.full(n, 1.0 / n)
    axes, semi, centre = np.zeros((3, 3)), np.zeros(d), centroid.copy()
    uniform_ok = False
    uc, ug, ncc = np.zeros(d), np.zeros(n), 0.0
    if n <= d + 2:
        uc, ug, ncc, uniform_ok = _uniform_g(white, d)
    if n == d + 1 and uniform_ok and ncc <= 1e-15:
        # A simplex: uniform weights are optimal. In whitened coordinates (U: orthonormal columns,
        # orthogonal to 1 but for rounding, whose mean c is negligible here) S = I / n and
        # g_i = n |z_i - c|^2 = d; the ellipsoid is sqrt(g_max / n) diag(sigma) on the basis V.
        g_max = ug.max()  # >= 0: each g_i is a sum of non-negative terms (den > 0)
        root = math.sqrt(g_max / n)
        semi = sigma[:d] * root
        axes = np.ascontiguousarray(vt.T)
        centre = _centre_in_metres(centroid, sigma, vt, d, uc)
        return True, axes, semi, centre, weights, g_max, g_max <= target, weights, True
    start = np.zeros(n)
    has_start = False
    if n == d + 1:
        start[:] = 1.0 / n
        has_start = True
    elif n == d + 2 and uniform_ok:
        # The leverages of the lifted points [z_i, 1] are (1 + g_i) / n at uniform weights,
        # and direct_weights wants them less 1 / n.
        start, has_start = direct_weights(ug / n, d, prev_weights, hint_ok)
    if has_start:
        c, chol, g_max, direct = _moments(white, start, d)
        if direct and g_max <= target:
            axes, semi, centre = _shape(centroid, sigma, vt, d, c, chol, g_max)
            return True, axes, semi, centre, start, g_max, True, start, True
    return False, axes, semi, centre, weights, 0.0, False, start, has_start


@kernel
def _iterative(white, sigma, vt, centroid, d, tol, max_iter, start, has_start, prev_weights,
               prev_ok):  # fmt: skip
    """The fit by the active-set Newton method; ``(axes, semi, centre, weights, g_max,
    iterations, converged)``."""
    n = white.shape[0]
    x = np.ones((n, d + 1))
    x[:, :d] = white[:, :d]
    weights, q, w_max, iterations, converged = fit_weights(
        x, tol, max_iter, start, has_start, prev_weights, prev_ok
    )
    c, chol, ok = centre_and_cholesky(q, d)
    if not ok:
        # Whitened coordinates are orthonormal and centred: uniform weights always give
        # a definite S (their Q is diag(1/n, ..., 1/n, 1) but for rounding).
        weights, q, w_max, iterations, converged = solve_dual(x, np.full(n, 1.0 / n), tol, 0)
        iterations, converged = 0, False
        c, chol, ok = centre_and_cholesky(q, d)
    g_max = w_max - 1.0
    axes, semi, centre = _shape(centroid, sigma, vt, d, c, chol, g_max)
    return axes, semi, centre, weights, g_max, iterations, converged


@kernel
def _finish(points, axes, semi, centre, weights, d, thickness, has_prev, prev, out):
    """Complete the axes to a right-handed frame and the missing semi-axes with the thickness,
    match the previous fit's axes, enlarge to contain every point exactly, write ``out``."""
    # Right-handed frame: the third axis is the cross product of the first two.
    axes[0, 2] = axes[1, 0] * axes[2, 1] - axes[2, 0] * axes[1, 1]
    axes[1, 2] = axes[2, 0] * axes[0, 1] - axes[0, 0] * axes[2, 1]
    axes[2, 2] = axes[0, 0] * axes[1, 1] - axes[1, 0] * axes[0, 1]
    full = np.empty(3)
    for k in range(3):
        full[k] = semi[k] if k < d else thickness * semi[d - 1]
    if has_prev:
        axes, full = match_previous(
            axes, full, prev[AXES : AXES + 9].reshape(3, 3), prev[SEMI_AXES : SEMI_AXES + 3]
        )
    # Mapping back to metres costs about eps * sigma_max / sigma_min of relative accuracy across
    # a thin hull (up to ~2e-7 near the rank tolerance): re-enlarge so the points are inside as
    # evaluated by ellipsoid_contains, the representation callers actually use.
    excess = _max_mahalanobis(points, centre, axes, full)
    while excess > 1.0:
        # a few ulps beyond sqrt(excess): the rounding of the re-evaluation must not leave a
        # point at 1 + eps (one pass suffices in practice; the loop makes it certain)
        grow = math.sqrt(excess) * (1.0 + 4.0 * EPS)
        for k in range(3):
            full[k] *= grow
        excess = _max_mahalanobis(points, centre, axes, full)
    for k in range(3):
        out[CENTER + k] = centre[k]
        out[SEMI_AXES + k] = full[k]
        for j in range(3):
            out[AXES + 3 * k + j] = axes[k, j]
    for i in range(weights.shape[0]):
        out[WEIGHTS + i] = weights[i]


@kernel
def _degenerate(points, centroid, degenerate_radius, has_prev, prev, out):
    """All points coincide (rank 0): a sphere of ``degenerate_radius`` at the point."""
    n = points.shape[0]
    for k in range(3):
        out[CENTER + k] = centroid[k]
        out[SEMI_AXES + k] = degenerate_radius
        for j in range(3):
            if has_prev:
                out[AXES + 3 * k + j] = prev[AXES + 3 * k + j]
            else:
                out[AXES + 3 * k + j] = 1.0 if k == j else 0.0
    for i in range(n):
        out[WEIGHTS + i] = 1.0 / n


@kernel
def fit_direct(points, tol, rank_tol, thickness_fraction, prev, prev_rank, has_prev, out):
    """:func:`fit` when a closed form applies; ``(rank, iterations, gap, converged, solved)``,
    ``solved`` False (and ``out`` untouched) when :func:`fit` must iterate (or the points
    coincide, which it handles too)."""
    centroid, white, sigma, vt, d = hull(points, rank_tol)
    if d == 0:
        return 0, 0, 0.0, True, False
    prev_weights = prev[WEIGHTS:]
    hint_ok = has_prev and prev_rank == d and prev_weights.shape[0] == points.shape[0]
    ok, axes, semi, centre, weights, g_max, converged, _, _ = _closed_form(
        white, sigma, vt, centroid, d, tol, prev_weights, hint_ok
    )
    if not ok:
        return d, 0, math.nan, False, False
    _finish(points, axes, semi, centre, weights, d, thickness_fraction, has_prev, prev, out)
    return d, 0, g_max / d - 1.0, converged, True


@kernel
def fit(
    points: np.ndarray,
    tol: float,
    rank_tol: float,
    thickness_fraction: float,
    degenerate_radius: float,
    max_iter: int,
    prev: np.ndarray,
    prev_rank: int,
    has_prev: bool,
    out: np.ndarray,
) -> tuple[int, int, float, bool]:
    """The MVEE of ``points`` (n, 3), finite, n >= 1; see :func:`synergy_kin.objects.mvee`.

    ``prev`` is the previous step's fit buffer (:mod:`synergy_kin._kernels.layout`), used when
    ``has_prev``. Writes ``out``, the fit buffer (centre, semi-axes, axes, weights); returns
    ``(rank, iterations, gap, converged)``.
    """
    centroid, white, sigma, vt, d = hull(points, rank_tol)
    if d == 0:
        _degenerate(points, centroid, degenerate_radius, has_prev, prev, out)
        return 0, 0, 0.0, True
    prev_weights = prev[WEIGHTS:]
    hint_ok = has_prev and prev_rank == d and prev_weights.shape[0] == points.shape[0]
    ok, axes, semi, centre, weights, g_max, converged, start, has_start = _closed_form(
        white, sigma, vt, centroid, d, tol, prev_weights, hint_ok
    )
    iterations = 0
    if not ok:
        axes, semi, centre, weights, g_max, iterations, converged = _iterative(
            white, sigma, vt, centroid, d, tol, max_iter, start, has_start, prev_weights, hint_ok
        )
    _finish(points, axes, semi, centre, weights, d, thickness_fraction, has_prev, prev, out)
    return d, iterations, g_max / d - 1.0, converged


# -- the calls a run makes (synergy_kin._kernels.jit.calls): the virtual ellipsoid's fit of a
# hand's 3-5 points (objects/virtual_object.py: points (n, 3) C-contiguous float64, the options
# Python floats, the previous fit's rank a Python int, its flag a bool, the output buffer fresh)


def _fits(previous: bool, writable: bool) -> Examples:
    """Fits of 3 (a plane), 4 (a simplex) and 5 points (one more): cold, the previous buffer the
    layout's read-only stand-in; or warm from a previous fit of the same points moved, its buffer
    read-only (a ``VirtualObject``'s) or ``writable`` (the tracking loop's lean fit)."""
    out = []
    for n in (3, 4, 5):
        points = fingertips(n, n, flat=n == 3)
        prev = readonly(np.zeros(WEIGHTS))
        rank = -1
        if previous:
            prev = np.empty(WEIGHTS + n)
            rank = fit_direct(points, 1e-6, 1e-9, 0.1, readonly(np.zeros(WEIGHTS)), -1, False,
                              prev)[0]  # fmt: skip
            points = points + 1e-3 * np.arange(3 * n).reshape(n, 3) / n
            if not writable:
                readonly(prev)
        out.append((points, 1e-6, 1e-9, 0.1, prev, int(rank), previous, np.empty(WEIGHTS + n)))
    return out


@calls(fit_direct)
def _fit_direct_calls() -> Examples:
    """``fit_virtual_object("ellipsoid", ...)``, cold and warm (a mapping's step, a retargeting's
    calibration)."""
    return _fits(False, False) + _fits(True, False)


@calls(fit_direct, runs=("retargeting",))
def _fit_direct_lean_calls() -> Examples:
    """``fit_shape("ellipsoid", ...)`` of a retargeting's frames, warm from the last frame's
    (writable) buffer."""
    return _fits(True, True)
