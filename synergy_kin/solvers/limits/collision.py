"""Self-collision avoidance: the distance between links of different fingers kept >= a margin by
a velocity damper (mink's collision avoidance limit, pink's barriers).

For each pair of :class:`synergy_kin.hands.collision.CollisionModel` within ``reach`` [m], at
distance d with witness points and normal n, the distance moves as ``ḋ = n^T (J_b(p_b) -
J_a(p_a)) q̇``; the limit asks ``ḋ >= -gain (d - margin) / dt``, so that one step closes at most
``gain`` of the room left above the margin (a pair already closer than the margin must open
again). A pair beyond ``reach`` is left out: one step cannot close it, as long as no point moves
more than ``reach`` in one step.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from synergy_kin.errors import SolverError
from synergy_kin.solvers.limits.limit import Limit
from synergy_kin.solvers.problem import Constraint

if TYPE_CHECKING:
    from synergy_kin.hands.state import HandState

__all__ = ["SelfCollisionLimit"]


class SelfCollisionLimit(Limit):
    """Keep every pair of links of different fingers at least ``margin`` apart.

    Parameters
    ----------
    reach
        Pairs whose bounding spheres are within this distance [m] are checked.
    margin
        The smallest distance kept [m] (> 0: the linearised step keeps clear of contact).
    gain
        Fraction of the room above the margin one step may close, in (0, 1].
    """

    needs_collisions = True

    def __init__(self, reach: float = 0.02, margin: float = 5e-4, gain: float = 0.5) -> None:
        for label, value in (("reach", reach), ("margin", margin)):
            if not (np.isfinite(value) and value >= 0.0):
                raise SolverError(f"{label} must be a finite number >= 0 [m], got {value!r}")
        if not (np.isfinite(gain) and 0.0 < gain <= 1.0):
            raise SolverError(f"gain must be in (0, 1], got {gain!r}")
        self.reach, self.margin, self.gain = float(reach), float(margin), float(gain)

    def constraint(self, state: HandState, dt: float) -> Constraint | None:
        near = [pd for pd in state.distances(self.reach) if pd.distance < self.reach]
        if not near:
            return None
        G = -state.distance_jacobians(near)
        h = np.array([self.gain * (pd.distance - self.margin) / dt for pd in near])
        return Constraint(G, h)
