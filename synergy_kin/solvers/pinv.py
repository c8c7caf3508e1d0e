"""The paper's solver: the Moore-Penrose pseudo-inverse, ``q̇ = J^# ṗ*``."""

from __future__ import annotations

import numpy as np

from synergy_kin._math import pinv
from synergy_kin.solvers.damping import Damping, check_system
from synergy_kin.solvers.problem import Box
from synergy_kin.solvers.solver import Problem, Solved, Solver, register_solver

__all__ = ["PinvSolver"]


@register_solver
class PinvSolver(Solver):
    """``q̇ = J^# ṗ*`` (Moore-Penrose, cut-off :data:`synergy_kin._math.PINV_RCOND`); ignores
    joint limits and damping."""

    name = "pinv"

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return pinv(J)

    def problem(
        self,
        J: np.ndarray,
        e: np.ndarray,
        rank: int | None = None,
        damping: Damping | None = None,
        box: Box | None = None,
    ) -> Problem:
        J, e = check_system(J, e, columns=False)
        return Solved(pinv(J) @ e)
