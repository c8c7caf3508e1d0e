"""The paper's solver: the Moore-Penrose pseudo-inverse, ``q̇ = J^# ṗ*``."""

from __future__ import annotations

import numpy as np

from synergy_kin._math import pinv
from synergy_kin.solvers.solver import Solver, register_solver

__all__ = ["PinvSolver"]


@register_solver
class PinvSolver(Solver):
    """``q̇ = J^# ṗ*`` (Moore-Penrose, cut-off :data:`synergy_kin._math.PINV_RCOND`); ignores
    joint limits."""

    name = "pinv"

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return pinv(J)
