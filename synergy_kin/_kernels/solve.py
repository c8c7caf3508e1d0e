"""Compiled joint-velocity solves: the damping near singular configurations, the damped least-
squares solve, the QP's objective and the step bounds of the joint limits.

The checked wrappers are in :mod:`synergy_kin.solvers`; the formulas are documented there.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from synergy_kin._kernels.linalg import cholesky_solve

__all__ = [
    "DLS_OK",
    "DLS_UNDAMPED",
    "DLS_NOT_DEFINITE",
    "DLS_NO_EIGENVALUES",
    "gram_sigma",
    "damping_squared",
    "dls",
    "qp_objective",
    "clip",
    "step_bounds",
]

#: Status of :func:`dls`: solved; no damping (the caller takes the pseudo-inverse); the damped
#: Gram matrix is not positive definite; its eigenvalues did not converge (NaN or inf in J).
DLS_OK, DLS_UNDAMPED, DLS_NOT_DEFINITE, DLS_NO_EIGENVALUES = 0, 1, 2, 3


@njit(cache=True)
def gram_sigma(J: np.ndarray, rank: int):
    """The smaller Gram matrix of J and σ_rank(J) (``rank`` 0: all)."""
    gram = J @ J.T if J.shape[0] <= J.shape[1] else J.T @ J
    return gram, _sigma(gram, rank)


@njit(cache=True)
def _sigma(gram: np.ndarray, rank: int) -> float:
    """σ_rank of J from its Gram matrix (``rank`` 0: all); NaN when the eigenvalues do not
    converge."""
    n = gram.shape[0]
    r = n if rank == 0 else min(rank, n)
    try:
        w = np.linalg.eigvalsh(gram)  # ascending
    except Exception:  # numba raises LinAlgError when it does not converge
        return math.nan
    return math.sqrt(max(w[n - r], 0.0))


@njit(cache=True)
def _exceeds(gram: np.ndarray, rank: int, threshold: float) -> bool:
    """Whether σ_rank(J) > ``threshold`` for sure, by a Cholesky factorisation of
    ``gram - threshold² I`` (it exists iff every eigenvalue of gram exceeds threshold²): much
    cheaper than the eigenvalues, and all the damping needs away from singularities. Only for a
    full generic rank (a rank-deficient-by-design gram has zero eigenvalues)."""
    n = gram.shape[0]
    if not (rank == 0 or rank >= n) or not threshold > 0.0:
        return False
    shifted = gram.copy()
    for i in range(n):
        shifted[i, i] -= threshold * threshold
    try:
        np.linalg.cholesky(shifted)
    except Exception:  # numba raises LinAlgError when not definite
        return False
    return True


@njit(cache=True)
def _damping_of(gram: np.ndarray, rank: int, damping, threshold, max_damping):
    """λ² for J from its Gram matrix (see :func:`damping_squared`); NaN when σ could not be
    computed."""
    if _exceeds(gram, rank, threshold):
        return damping * damping  # σ > ε: no rise (the formula's value, without σ)
    sigma = _sigma(gram, rank)
    if not math.isfinite(sigma):
        return math.nan
    return damping_squared(sigma, damping, threshold, max_damping)


@njit(cache=True)
def damping_squared(sigma: float, damping: float, threshold: float, max_damping: float) -> float:
    """λ² = damping², raised by max_damping² (1 - (σ/ε)²) when σ < ε."""
    lam2 = damping * damping
    if threshold > 0 and sigma < threshold:
        lam2 += max_damping * max_damping * (1.0 - (sigma / threshold) ** 2)
    return lam2


@njit(cache=True)
def dls(J, rhs, rank, damping, threshold, max_damping):
    """``J^T (J J^T + λ² I)^-1 rhs`` with λ² from σ_rank(J), by Cholesky on the smaller Gram
    matrix; returns the solution and a status (``DLS_*``)."""
    m, n = J.shape
    gram = J @ J.T if m <= n else J.T @ J
    b = rhs if m <= n else J.T @ rhs
    lam2 = _damping_of(gram, rank, damping, threshold, max_damping)
    if not math.isfinite(lam2):
        return b, DLS_NO_EIGENVALUES
    if lam2 == 0.0:
        return b, DLS_UNDAMPED
    for i in range(gram.shape[0]):
        gram[i, i] += lam2
    b, ok = cholesky_solve(gram, b)
    if not ok:
        return b, DLS_NOT_DEFINITE
    return (J.T @ b if m <= n else b), DLS_OK


@njit(cache=True)
def qp_objective(J, target, rank, damping, threshold, max_damping):
    """The DLS objective as a QP: ``P = J^T J + λ² I``, ``c = -J^T target`` with the damping of
    :func:`dls`; ok flag False when σ_rank(J) could not be computed."""
    P = J.T @ J
    lam2 = _damping_of(J @ J.T if J.shape[0] <= J.shape[1] else P, rank, damping, threshold,
                       max_damping)  # fmt: skip
    for i in range(P.shape[0]):
        P[i, i] += lam2
    return P, -(J.T @ target), math.isfinite(lam2)


@njit(cache=True)
def clip(x, lb, ub):
    """``x`` clipped to ``[lb, ub]``, entry by entry (in place; returns ``x``)."""
    for i in range(x.shape[0]):
        x[i] = min(max(x[i], lb[i]), ub[i])
    return x


@njit(cache=True)
def step_bounds(q, lower, upper, velocity, dt):
    """Joint-velocity bounds that keep ``q + q̇ dt`` within the limits and ``|q̇|`` within speed."""
    n = q.shape[0]
    lb, ub = np.empty(n), np.empty(n)
    for i in range(n):
        ub[i] = min(velocity[i], (upper[i] - q[i]) / dt)
        # A configuration already past a limit may only move back: keep the box non-empty.
        lb[i] = min(max(-velocity[i], (lower[i] - q[i]) / dt), ub[i])
    return lb, ub
