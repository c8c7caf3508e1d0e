"""Compiled MVEE dual solver for the general case: an active-set Newton method.

Used only when no closed form applies (more than d + 2 points spanning d dimensions, or a closed
form that rounding spoiled): :func:`synergy_kin._kernels.mvee.fit` calls it; the common fits of a
hand's 3-5 fingertips never do, so this module is compiled on first need.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import kernel

__all__ = ["SINGULAR", "solve_dual", "fit_weights", "centre_and_cholesky"]

# Relative Tikhonov term on the Newton Hessian: it is singular when the support holds duplicate or
# symmetric points (e.g. a cube's vertices), where log det is flat along the null space anyway.
_HESSIAN_REG = 1e-12
_ARMIJO = 1e-4

# Status of solve_dual: the starting weights do not span the hull (Q singular).
SINGULAR = -1


@kernel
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


@kernel
def _logdet(q: np.ndarray) -> float:
    sign, value = np.linalg.slogdet(q)
    return value if sign > 0.0 else -math.inf


@kernel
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


@kernel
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
    u, Q, max omega, iterations (or ``SINGULAR`` when the start does not span the hull),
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
            return u, q, math.nan, SINGULAR, False
        omega = np.sum(y * x, axis=1)
        j = int(np.argmax(omega))
        w_max = omega[j]
        if not math.isfinite(w_max) or omega.min() < 1.0 - 1e-6:
            # omega_i >= 1 holds for any positive definite Q: a violation means Q is singular.
            return u, q, math.nan, SINGULAR, False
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
            return u, q, math.nan, SINGULAR, False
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
    return u, q, math.nan, SINGULAR, False  # unreachable: the loop returns at max_iter


@kernel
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


@kernel
def fit_weights(x, tol, max_iter, start, has_start, prev_weights, prev_ok):
    """Solve the dual from ``start``, else the previous weights if usable, else a cold start,
    else (unconverged) uniform weights."""
    n, m = x.shape
    if has_start:
        u, q, w_max, it, ok = solve_dual(x, start, tol, max_iter)
        if it != SINGULAR:
            return u, q, w_max, it, ok
    if prev_ok:
        total = prev_weights.sum()
        if math.isfinite(total) and total > 0.0 and prev_weights.min() >= 0.0:
            u, q, w_max, it, ok = solve_dual(x, prev_weights / total, tol, max_iter)
            if it != SINGULAR:
                return u, q, w_max, it, ok  # else the previous support no longer spans the hull
    u, q, w_max, it, ok = solve_dual(x, _cold_start(x[:, :-1].copy()), tol, max_iter)
    if it != SINGULAR:
        return u, q, w_max, it, ok
    # Whitened coordinates are orthonormal and centred, so uniform weights give a perfectly
    # conditioned Q = diag(1/n, ..., 1/n, 1); only rounding on a pathological start gets here.
    u, q, w_max, _, _ = solve_dual(x, np.full(n, 1.0 / n), tol, 0)
    return u, q, w_max, 0, False


@kernel
def centre_and_cholesky(q: np.ndarray, d: int) -> tuple[np.ndarray, np.ndarray, bool]:
    """Whitened centre c and Cholesky factor of S = Q_zz - c c^T (the Schur complement of
    Q = [[sum u z z^T, c], [c^T, 1]], so max g = max omega - 1); ok False unless S > 0."""
    c = q[:d, d].copy()
    try:
        chol = np.ascontiguousarray(np.linalg.cholesky(q[:d, :d] - np.outer(c, c)))
    except Exception:  # numba raises LinAlgError when not definite
        return c, np.zeros((d, d)), False
    return c, chol, True
