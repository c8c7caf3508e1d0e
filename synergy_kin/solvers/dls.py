"""Damped least squares, with the damping raised near singular configurations
(:mod:`synergy_kin.solvers.damping`): ``q̇ = J^T (J J^T + λ² I)^-1 ṗ*``."""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels import solve as kernels
from synergy_kin._math import pinv
from synergy_kin.errors import SolverError
from synergy_kin.solvers.damping import (
    DEFAULT_DAMPING,
    DEFAULT_MAX_DAMPING,
    DEFAULT_SINGULAR_THRESHOLD,
    Damping,
    check_system,
    rank_arg,
)
from synergy_kin.solvers.problem import Box
from synergy_kin.solvers.solver import Problem, Solved, Solver, register_solver

__all__ = ["DampedSolver", "DlsSolver", "dls_solve"]


def dls_solve(J: np.ndarray, rhs: np.ndarray, rank: int | None, damping: Damping) -> np.ndarray:
    """``J^T (J J^T + λ² I)^-1 rhs`` through the smaller Gram matrix (Cholesky), λ² of
    ``damping`` at J; ``rhs`` a vector, or a matrix solved column by column."""
    J, rhs = check_system(J, rhs, columns=True)
    if rhs.ndim == 2:
        return np.column_stack([dls_solve(J, col, rank, damping) for col in rhs.T])
    r = rank_arg(rank)
    x, status = kernels.dls(J, rhs, r, damping.damping, damping.singular_threshold, -1.0)
    if status == kernels.DLS_NEEDS_SIGMA:
        x, status = kernels.dls(J, rhs, r, damping.damping, 0.0, damping.lam2(J, r))
    if status == kernels.DLS_UNDAMPED:
        return pinv(J) @ rhs
    if status == kernels.DLS_NOT_DEFINITE:
        raise SolverError("damped least-squares system is not positive definite; raise damping")
    return x


class DampedSolver(Solver):
    """A solver with a damping schedule, whose linear map is the damped least-squares one.

    Parameters
    ----------
    damping, singular_threshold, max_damping
        The schedule (:class:`~synergy_kin.solvers.damping.Damping`) [m].
    """

    def __init__(
        self,
        damping: float = DEFAULT_DAMPING,
        singular_threshold: float = DEFAULT_SINGULAR_THRESHOLD,
        max_damping: float = DEFAULT_MAX_DAMPING,
    ) -> None:
        self.damping = Damping(damping, singular_threshold, max_damping)

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return dls_solve(J, np.eye(np.shape(J)[0]), rank, self.damping)


@register_solver
class DlsSolver(DampedSolver):
    """Damped least squares with damping raised near singular configurations (the parameters of
    :class:`DampedSolver`); ignores joint limits."""

    name = "dls"

    def problem(
        self,
        J: np.ndarray,
        e: np.ndarray,
        rank: int | None = None,
        damping: Damping | None = None,
        box: Box | None = None,
    ) -> Problem:
        return Solved(dls_solve(J, e, rank, damping or self.damping))
