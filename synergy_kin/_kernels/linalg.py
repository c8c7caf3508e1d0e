"""Compiled dense linear algebra for the per-step kernels: matrices of 3-20 rows and 3-20 columns.

At this size LAPACK's call overhead through numba (finiteness checks, copies, workspace queries)
costs more than the arithmetic, so the two factorizations the kernels need most often are here:
a one-sided Jacobi SVD of tall matrices with at most three columns (the point sets of
:mod:`synergy_kin._kernels.mvee`) and a Cholesky factorisation with its triangular solves for the
normal equations of the object rates and of the damped least-squares solve. (Numba's LAPACK
wrappers also cost compile time: every kernel that uses one compiles it.)
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import kernel

__all__ = [
    "EPS",
    "svd_columns",
    "cholesky_factor",
    "cholesky_solve",
    "matvec",
    "rmatvec",
    "gram_rows",
    "gram_cols",
]

#: Machine epsilon of float64 (a literal: numba folds module constants into the kernels).
EPS = 2.220446049250313e-16


@kernel
def svd_columns(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Thin SVD ``u, s, vt`` of a tall matrix with few columns (m x k, m >= k, k <= 3), singular
    values descending, by one-sided Jacobi rotations (Hestenes).

    Jacobi resolves small singular values relative to their own size when the matrix is graded
    (a thin point set), which the thin directions of the MVEE's hull need. Columns of ``u`` for
    zero singular values are zero.
    """
    m, k = a.shape
    u = a.copy()
    v = np.eye(k)
    for _ in range(60):  # converges in a few sweeps; the cap is a safety net
        rotated = False
        for i in range(k - 1):
            for j in range(i + 1, k):
                alpha = beta = gamma = 0.0
                for r in range(m):
                    alpha += u[r, i] * u[r, i]
                    beta += u[r, j] * u[r, j]
                    gamma += u[r, i] * u[r, j]
                # alpha, beta: sums of squares, so the root's argument is >= 0 (or NaN)
                if gamma == 0.0 or abs(gamma) <= EPS * math.sqrt(alpha * beta):
                    continue
                rotated = True
                # the rotation that makes columns i and j orthogonal (the smaller root of
                # t^2 + 2 zeta t - 1 = 0, |angle| <= 45 degrees)
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                sn = c * t
                for r in range(m):
                    x, y = u[r, i], u[r, j]
                    u[r, i], u[r, j] = c * x - sn * y, sn * x + c * y
                for r in range(k):
                    x, y = v[r, i], v[r, j]
                    v[r, i], v[r, j] = c * x - sn * y, sn * x + c * y
        if not rotated:
            break
    norms = np.zeros(k)
    for j in range(k):
        acc = 0.0
        for r in range(m):
            acc += u[r, j] * u[r, j]
        norms[j] = math.sqrt(acc)  # a sum of squares
    for i in range(1, k):  # stable insertion sort, descending, moving columns of u and v along
        j = i
        while j > 0 and norms[j - 1] < norms[j]:
            norms[j - 1], norms[j] = norms[j], norms[j - 1]
            for r in range(m):
                u[r, j - 1], u[r, j] = u[r, j], u[r, j - 1]
            for r in range(k):
                v[r, j - 1], v[r, j] = v[r, j], v[r, j - 1]
            j -= 1
    vt = np.empty((k, k))
    for p in range(k):
        scale = 1.0 / norms[p] if norms[p] > 0.0 else 0.0
        for r in range(m):
            u[r, p] *= scale
        for r in range(k):
            vt[p, r] = v[r, p]
    return u, norms, vt


@kernel
def cholesky_factor(a: np.ndarray) -> tuple[np.ndarray, bool]:
    """Lower Cholesky factor L of a symmetric ``a`` (k x k, its lower triangle is read), and
    whether ``a`` is positive definite (L is only partly filled when not)."""
    k = a.shape[0]
    low = np.zeros((k, k))
    for j in range(k):
        acc = a[j, j]
        for m in range(j):
            acc -= low[j, m] * low[j, m]
        if not acc > 0.0:  # not definite (or NaN)
            return low, False
        low[j, j] = math.sqrt(acc)
        for i in range(j + 1, k):
            acc = a[i, j]
            for m in range(j):
                acc -= low[i, m] * low[j, m]
            low[i, j] = acc / low[j, j]
    return low, True


@kernel
def cholesky_solve(gram: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, bool]:
    """Solve ``gram x = b`` for a symmetric positive definite ``gram`` (k x k, b of length k);
    ok flag False, and ``b`` returned, when the Cholesky factorization fails (not definite)."""
    k = gram.shape[0]
    low, ok = cholesky_factor(gram)
    if not ok:
        return b, False
    x = b.copy()
    for i in range(k):  # L y = b, then L^T x = y
        acc = x[i]
        for j in range(i):
            acc -= low[i, j] * x[j]
        x[i] = acc / low[i, i]
    for i in range(k - 1, -1, -1):
        acc = x[i]
        for j in range(i + 1, k):
            acc -= low[j, i] * x[j]
        x[i] = acc / low[i, i]
    return x, True


# Small products as loops: numba's ``@`` goes through BLAS wrappers that every kernel using one
# compiles, and at these sizes their call costs more than the arithmetic.
@kernel
def matvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``a @ x`` for a (m, n) matrix and an (n,) vector."""
    m, n = a.shape
    out = np.zeros(m)
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += a[i, j] * x[j]
        out[i] = acc
    return out


@kernel
def rmatvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``a.T @ x`` for a (m, n) matrix and an (m,) vector."""
    m, n = a.shape
    out = np.zeros(n)
    for i in range(m):
        xi = x[i]
        for j in range(n):
            out[j] += a[i, j] * xi
    return out


@kernel
def gram_rows(a: np.ndarray) -> np.ndarray:
    """``a @ a.T``, symmetric."""
    m, n = a.shape
    out = np.empty((m, m))
    for i in range(m):
        for j in range(i + 1):
            acc = 0.0
            for c in range(n):
                acc += a[i, c] * a[j, c]
            out[i, j] = out[j, i] = acc
    return out


@kernel
def gram_cols(a: np.ndarray) -> np.ndarray:
    """``a.T @ a``, symmetric."""
    m, n = a.shape
    out = np.zeros((n, n))
    for r in range(m):
        for i in range(n):
            ari = a[r, i]
            for j in range(i + 1):
                out[i, j] += ari * a[r, j]
    for i in range(n):
        for j in range(i):
            out[j, i] = out[i, j]
    return out
