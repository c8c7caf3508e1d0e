"""The limit interface: rows ``G q̇ <= h`` a solve must keep, from a hand's state."""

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

    def correct(self, state: HandState, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        """The configuration the step ends at, where the linearised rows let ``q_to`` break
        what they stand for (default: ``q_to``). May move ``state``."""
        return q_to
