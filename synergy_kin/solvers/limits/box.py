"""A fixed box on the joint velocity (a fit's limits relative to a posture of its own)."""

from __future__ import annotations

import numpy as np

from synergy_kin.hands.state import HandState
from synergy_kin.solvers.limits.limit import Limit, LimitStep

__all__ = ["BoxLimit"]


class BoxLimit(Limit):
    """``lower <= q̇ dt <= upper``, whatever the state: bounds on the step itself [rad].

    Parameters
    ----------
    lower, upper
        The bounds of the step (nq,) [rad], ``lower <= upper``.
    """

    def __init__(self, lower: np.ndarray, upper: np.ndarray) -> None:
        self.lower, self.upper = lower, upper

    def step(self, state: HandState, dt: float) -> LimitStep:
        if dt == 1.0:  # a fit's step: the bounds as they are
            return LimitStep(box=(self.lower, self.upper))
        return LimitStep(box=(self.lower / dt, self.upper / dt))
