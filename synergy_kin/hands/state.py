"""A hand's state in a loop: its configuration, Pinocchio's data and the collision data, updated
once a step, from which every task and limit of that step reads (pink's ``Configuration``).

The :class:`~synergy_kin.hands.Hand` stays the model (kinematic tree, joint order, limits,
reference points); a :class:`HandState` holds what changes with ``q``, so that several loops may
share one hand, and one step computes the forward kinematics and the Jacobians once for all its
tasks and limits.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from synergy_kin.hands.collision import CollisionModel, PairDistance
    from synergy_kin.hands.hand import Hand

__all__ = ["HandState"]


class HandState:
    """``hand`` at a configuration, with its own Pinocchio data (and collision data).

    Parameters
    ----------
    hand
        The hand model.
    q
        The configuration [rad], hand joint order (checked once here).
    collisions
        Keep the self-collision geometry's placements up to date too
        (:meth:`synergy_kin.Hand.collision_model`).
    """

    def __init__(self, hand: Hand, q: np.ndarray, collisions: bool = False) -> None:
        self.hand = hand
        self.data = hand.model.createData()
        self.collision: CollisionModel | None = hand.collision_model() if collisions else None
        self.geometry_data = self.collision.data() if self.collision is not None else None
        self.update(hand.as_configuration(q))

    def update(self, q: np.ndarray) -> None:
        """Move to ``q`` (a float array (nq,) [rad], not checked: the loop's own): forward
        kinematics, joint Jacobians, the reference points and the collision placements."""
        self.q = q
        hand = self.hand
        pin.computeJointJacobians(hand.model, self.data, hand.to_pinocchio_unchecked(q))
        self.points, self.jacobian = hand.point_kinematics(self.data)
        if self.collision is not None:
            pin.updateGeometryPlacements(
                hand.model, self.data, self.collision.geometry, self.geometry_data
            )

    def distances(self, reach: float) -> list[PairDistance]:
        """The self-collision pairs within ``reach`` [m] and their signed distances now."""
        if self.collision is None or self.geometry_data is None:
            return []
        return self.collision.distances(self.geometry_data, reach)

    def distance_jacobian(self, pd: PairDistance) -> np.ndarray:
        """d(distance)/dq (nq,) of a pair at its witness points: ``n^T (J_b(p_b) - J_a(p_a))``
        in the hand's joint order (each witness point fixed on its geometry)."""
        assert self.collision is not None
        a, b = self.collision.pairs[pd.pair]
        J6 = self.data.J.reshape(6, -1)
        n = pd.normal
        row = np.zeros(J6.shape[1])
        for geometry, point, sign in ((b, pd.point_b, 1.0), (a, pd.point_a, -1.0)):
            mask = self.collision.supports[geometry]
            # v_p = v + ω × p: n·v_p = n·v + (p × n)·ω
            row[mask] += sign * (n @ J6[:3, mask] + np.cross(point, n) @ J6[3:, mask])
        return row @ self.hand.velocity_coupling
