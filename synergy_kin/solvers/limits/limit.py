"""The limit interface: what a limit asks of one step of a solve.

A limit has one method, :meth:`Limit.step`: from the hand's state and the step ``dt`` it gives a
:class:`LimitStep`, which holds everything the limit knows about that step and nothing after it
(so one limit serves any number of loops). A step may bound the joint velocity by a box (the
joint limits: a QP takes it as its bounds), give rows ``G q̇ <= h`` at once
(:meth:`LimitStep.first`), or as a solution needs them (:meth:`LimitStep.missing`: a limit with
many rows that rarely bind, such as pairs of links far apart, builds only those a solution may
break; the problem is convex, so the solution every row left out holds at is the solution with
all of them), and correct the configuration the step ends at where its linear rows stand for
something that is not linear (:meth:`LimitStep.correct`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from synergy_kin.hands.state import HandState
from synergy_kin.solvers.problem import Box, Constraint

__all__ = ["Limit", "LimitStep"]


class LimitStep:
    """One step of a limit: a box, rows given at first, none later, no correction (the
    default of each part).

    Parameters
    ----------
    box
        ``(lb, ub)`` [rad/s], or None.
    rows
        Rows ``G q̇ <= h`` given to the first solve, or None.
    """

    def __init__(self, box: Box | None = None, rows: Constraint | None = None) -> None:
        self.box, self.rows = box, rows

    def first(self) -> Constraint | None:
        """The rows the first solve of the step is given."""
        return self.rows

    def missing(self, qdot: np.ndarray) -> Constraint | None:
        """Rows not given yet that ``qdot`` [rad/s] may break, or None when every row left out
        holds at it."""
        return None

    def rest(self) -> Constraint | None:
        """Every row not given yet (a solve that ran out of rounds takes them all)."""
        return None

    def correct(self, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        """The configuration the step from ``q_from`` ends at, for ``q_to`` [rad] the solution
        reaches (default: ``q_to``). May move the state."""
        return q_to


class Limit(ABC):
    """A limit on the joint velocity of each step, from the hand's state."""

    #: Whether the hand's state must keep its collision placements up to date for this limit.
    needs_collisions: ClassVar[bool] = False

    @abstractmethod
    def step(self, state: HandState, dt: float) -> LimitStep:
        """What the limit asks of the step ``dt`` [s] from ``state`` (q̇ [rad/s] in the hand's
        joint order)."""
