"""Compiled joint-velocity solves: the damped least-squares solve, the QP's objective, the step
bounds of the joint limits.

The checked wrappers are in :mod:`synergy_kin.solvers`; the formulas are documented there. The
damping λ² depends on σ_min(J) only near a singular configuration: away from one a Cholesky test
proves σ_min above the threshold, and the eigenvalues (:func:`gram_sigma`, a LAPACK call) are
computed, and compiled, only when that test fails.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.linalg import (
    cholesky_factor,
    cholesky_solve,
    gram_cols,
    gram_rows,
    rmatvec,
)
from synergy_kin._kernels.samples import generator

__all__ = [
    "DLS_OK",
    "DLS_UNDAMPED",
    "DLS_NOT_DEFINITE",
    "DLS_NEEDS_SIGMA",
    "gram_sigma",
    "dls",
    "qp_objective",
    "clip",
    "step_bounds",
]

#: Status of :func:`dls` and :func:`qp_objective`: solved; no damping (the caller takes the
#: pseudo-inverse); the damped Gram matrix is not positive definite; λ² needs σ_min (the caller
#: computes it with :func:`gram_sigma` and calls again with it).
DLS_OK, DLS_UNDAMPED, DLS_NOT_DEFINITE, DLS_NEEDS_SIGMA = 0, 1, 2, 3


@kernel
def gram_sigma(J: np.ndarray, rank: int):
    """The smaller Gram matrix of J and σ_rank(J) (``rank`` 0: all); NaN when the eigenvalues do
    not converge (NaN or inf in J)."""
    gram = J @ J.T if J.shape[0] <= J.shape[1] else J.T @ J
    n = gram.shape[0]
    r = n if rank == 0 else min(rank, n)
    try:
        w = np.linalg.eigvalsh(gram)  # ascending
    except Exception:  # numba raises LinAlgError when it does not converge
        return gram, math.nan
    return gram, math.sqrt(max(w[n - r], 0.0))


@kernel
def _lam2(g: np.ndarray, rank: int, damping: float, threshold: float, lam2: float) -> float:
    """``lam2`` when given (>= 0); else damping² without a threshold, or when σ_rank(J) >
    threshold for sure, by a Cholesky factorisation of ``gram - threshold² I`` (it exists iff
    every eigenvalue exceeds threshold²; only for a full generic rank, a rank-deficient-by-design
    gram has zero eigenvalues); else -1 (σ is needed)."""
    if lam2 >= 0.0:
        return lam2
    if not threshold > 0.0:  # no singularity damping: σ does not matter
        return damping * damping
    n = g.shape[0]
    if not (rank == 0 or rank >= n):
        return -1.0
    shifted = g.copy()
    for i in range(n):
        shifted[i, i] -= threshold * threshold
    _, definite = cholesky_factor(shifted)
    return damping * damping if definite else -1.0


@kernel
def dls(J, rhs, rank, damping, threshold, lam2):
    """``J^T (J J^T + λ² I)^-1 rhs`` by Cholesky on the smaller Gram matrix, λ² given (``lam2``
    >= 0) or found away from singularities (``lam2`` < 0, see :func:`_lam2`); returns the
    solution and a status (``DLS_*``)."""
    m, n = J.shape
    g = gram_rows(J) if m <= n else gram_cols(J)
    b = rhs.copy() if m <= n else rmatvec(J, rhs)
    lam2 = _lam2(g, rank, damping, threshold, lam2)
    if lam2 < 0.0:
        return b, DLS_NEEDS_SIGMA
    if lam2 == 0.0:
        return b, DLS_UNDAMPED
    for i in range(g.shape[0]):
        g[i, i] += lam2
    b, ok = cholesky_solve(g, b)
    if not ok:
        return b, DLS_NOT_DEFINITE
    return (rmatvec(J, b) if m <= n else b), DLS_OK


@kernel
def qp_objective(J, target, rank, damping, threshold, lam2):
    """The DLS objective as a QP: ``P = J^T J + λ² I``, ``c = -J^T target``, λ² as in
    :func:`dls`; status ``DLS_OK`` or ``DLS_NEEDS_SIGMA``."""
    P = gram_cols(J)
    c = -rmatvec(J, target)
    lam2 = _lam2(gram_rows(J) if J.shape[0] <= J.shape[1] else P, rank, damping, threshold, lam2)
    if lam2 < 0.0:
        return P, c, DLS_NEEDS_SIGMA
    for i in range(P.shape[0]):
        P[i, i] += lam2
    return P, c, DLS_OK


@kernel
def clip(x, lb, ub):
    """``x`` clipped to ``[lb, ub]``, entry by entry (in place; returns ``x``)."""
    for i in range(x.shape[0]):
        x[i] = min(max(x[i], lb[i]), ub[i])
    return x


@kernel
def step_bounds(q, lower, upper, velocity, dt):
    """Joint-velocity bounds that keep ``q + q̇ dt`` within the limits and ``|q̇|`` within speed."""
    n = q.shape[0]
    lb, ub = np.empty(n), np.empty(n)
    for i in range(n):
        ub[i] = min(velocity[i], (upper[i] - q[i]) / dt)
        # A configuration already past a limit may only move back: keep the box non-empty.
        lb[i] = min(max(-velocity[i], (lower[i] - q[i]) / dt), ub[i])
    return lb, ub


# -- the calls a run makes (synergy_kin._kernels.jit.calls): the solvers (solvers/), in every run;
# J (m, n) and every vector C-contiguous float64, the rank a Python int, the rest Python floats


def _jacobians() -> list[tuple[np.ndarray, np.ndarray, int]]:
    """A task's J and right-hand side: wide (fewer rows than joints), tall, and rank-deficient
    by design (a coupled hand: its generic rank below its rows)."""
    rng = generator(6)
    wide, tall = rng.normal(size=(9, 16)), rng.normal(size=(15, 6))
    deficient = rng.normal(size=(9, 4)) @ rng.normal(size=(4, 12))
    return [(wide, rng.normal(size=9), 9), (tall, rng.normal(size=15), 6),
            (deficient, rng.normal(size=9), 4)]  # fmt: skip


@calls(dls)
def _dls_calls() -> Examples:
    """``DlsSolver.solve`` (solvers/dls.py): λ² to be found (-1) with or without a singularity
    threshold, then given (after :func:`gram_sigma`)."""
    return [(J, rhs, rank, 0.01, threshold, lam2) for J, rhs, rank in _jacobians()
            for threshold, lam2 in ((0.01, -1.0), (0.0, -1.0), (0.0, 1e-4))]  # fmt: skip


@calls(gram_sigma)
def _gram_sigma_calls() -> Examples:
    """``DlsSolver.lam2`` (solvers/dls.py), near a singularity: σ_rank(J) (rank 0: all)."""
    return [(J, rank) for J, _, rank in _jacobians()] + [(_jacobians()[0][0], 0)]


@calls(qp_objective)
def _qp_objective_calls() -> Examples:
    """``QpSolver.solve`` (solvers/qp.py): as :func:`dls`'s."""
    return [(J, target, rank, 0.01, threshold, lam2) for J, target, rank in _jacobians()
            for threshold, lam2 in ((0.01, -1.0), (0.0, 1e-4))]  # fmt: skip


@calls(clip)
def _clip_calls() -> Examples:
    """``QpSolver`` (solvers/qp.py): its solution clipped to the box."""
    return [(np.array([-2.0, 0.5, 3.0]), np.full(3, -1.0), np.full(3, 1.0))]


@calls(step_bounds)
def _step_bounds_calls() -> Examples:
    """``JointLimits.step_bounds`` (solvers/limits/joint.py): q within and past its limits."""
    lower, upper, velocity = np.zeros(4), np.full(4, 1.5), np.full(4, 2.0)
    return [(np.array([0.5, -0.1, 1.6, 1.5]), lower, upper, velocity, 0.01)]
