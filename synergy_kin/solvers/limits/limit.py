"""The limit interface: rows ``G q̇ <= h`` a solve must keep, from a hand's state.

A limit may give its rows all at once (:meth:`Limit.constraint`) or as a solution needs them
(:meth:`Limit.initial_rows`, then :meth:`Limit.missing_rows` of each solution): a limit with many
rows that rarely bind (a pair of links far apart) builds only those a solution may break, and
the solve of :meth:`Solver.solve_limited <synergy_kin.solvers.Solver.solve_limited>` is the
one with every row (the rows left out hold at it).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from synergy_kin.hands.state import HandState
    from synergy_kin.solvers.problem import Constraint

__all__ = ["Limit"]


class Limit(ABC):
    """A limit on the joint velocity of one step: linear rows at the hand's state."""

    #: Whether the hand's state must keep its collision placements up to date for this limit.
    needs_collisions: bool = False

    @abstractmethod
    def constraint(self, state: HandState, dt: float) -> Constraint | None:
        """``G q̇ <= h`` (q̇ [rad/s] in the hand's joint order) for the step ``dt`` [s] from
        ``state``, or None when nothing binds."""

    def initial_rows(self, state: HandState, dt: float) -> Constraint | None:
        """The rows the first solve of a step is given (default: all of :meth:`constraint`)."""
        return self.constraint(state, dt)

    def missing_rows(self, state: HandState, dt: float, qdot: np.ndarray) -> Constraint | None:
        """Rows not given yet this step that ``qdot`` [rad/s] may break, or None when every row
        left out holds at it (default: None, :meth:`initial_rows` gave them all)."""
        return None

    def correct(self, state: HandState, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        """The configuration the step ends at, where the linearised rows let ``q_to`` break
        what they stand for (default: ``q_to``). May move ``state``."""
        return q_to
