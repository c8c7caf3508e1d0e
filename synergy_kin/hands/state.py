"""A hand's state in a loop: its configuration, Pinocchio's data and the collision data, updated
once a step, from which every task and limit of that step reads (pink's ``Configuration``).

The :class:`~synergy_kin.hands.Hand` stays the model (kinematic tree, joint order, limits,
reference points); a :class:`HandState` holds what changes with ``q``, so that several loops may
share one hand, and one step computes the forward kinematics and the Jacobians once for all its
tasks and limits.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from synergy_kin._kernels import collision as kernels
from synergy_kin.hands.collision import CollisionModel, PairDistance
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.points import PointSet

__all__ = ["HandState"]


class HandState:
    """``hand`` at a configuration, with its own Pinocchio data (and collision data).

    Parameters
    ----------
    hand
        The hand model.
    q
        The configuration [rad], hand joint order (checked once here); default: the hand's start.
    points
        The points whose positions and Jacobian each update computes (:attr:`points`,
        :attr:`jacobian`); default: the hand's reference points. Other sets are read from the
        same update with :meth:`point_kinematics`.
    collisions
        Keep the self-collision geometry's placements up to date too
        (:meth:`synergy_kin.Hand.collision_model`).
    jacobians
        Compute the joint Jacobians and the points' Jacobian each update (default); ``False``
        for a loop that only places the hand (forward kinematics, the points' positions, the
        collision placements: a grasp's closing, a run's measures), where :attr:`jacobian` is
        empty.

    Attributes
    ----------
    q
        The configuration now [rad].
    data
        Pinocchio's data at :attr:`q` (forward kinematics and joint Jacobians).
    points, jacobian
        The points (n, 3) [m, base frame] and their Jacobian (3n, nq) at :attr:`q`.
    """

    def __init__(
        self,
        hand: Hand,
        q: np.ndarray | None = None,
        *,
        points: PointSet | None = None,
        collisions: bool = False,
        jacobians: bool = True,
    ) -> None:
        self.hand, self.jacobians = hand, jacobians
        self.point_set = hand.reference_set if points is None else points
        self.data = hand.model.createData()
        self.collision: CollisionModel | None = hand.collision_model() if collisions else None
        self.reset()
        # a copy: the loop's own array (a hand's start is read-only)
        self.update(hand.as_configuration(hand.start if q is None else q).copy())

    def reset(self) -> None:
        """Forget what the collision queries remember (coal's starting guesses, the distances
        last computed), so that a loop run again computes exactly what it did."""
        self.geometry_data = self.collision.data() if self.collision is not None else None
        self._placed: bytes | None = None  # the joints the data were last computed at
        if self.collision is not None:
            # each pair's distance when last computed, and the joints then (the broad phase)
            n_pairs = len(self.collision.pairs)
            self._last = np.full(n_pairs, -np.inf)
            self._ref_q = np.zeros((n_pairs, self.hand.nq))
            self._first = np.array([a for a, _ in self.collision.pairs], dtype=np.int64)
            self._second = np.array([b for _, b in self.collision.pairs], dtype=np.int64)

    def update(self, q: np.ndarray) -> None:
        """Move to ``q`` (a float array (nq,) [rad], not checked: the loop's own): forward
        kinematics, joint Jacobians, the reference points and the collision placements (none
        computed again for the joints they were last computed at)."""
        self.q = q
        placed = q.tobytes()  # cheaper to compare than the values (a loop's every step)
        if placed == self._placed:
            return  # a step's check left the data here: the next step starts from them
        self._placed = placed
        hand = self.hand
        if self.jacobians:
            pin.computeJointJacobians(hand.model, self.data, hand.to_pinocchio_unchecked(q))
            self.points, self.jacobian = hand.point_kinematics(self.data, self.point_set)
        else:
            pin.forwardKinematics(hand.model, self.data, hand.to_pinocchio_unchecked(q))
            self.points = hand.point_positions(self.data, self.point_set)
            self.jacobian = np.zeros((0, hand.nq))
        if self.collision is not None:
            pin.updateGeometryPlacements(
                hand.model, self.data, self.collision.geometry, self.geometry_data
            )

    def point_kinematics(self, points: PointSet) -> tuple[np.ndarray, np.ndarray]:
        """Positions (n, 3) [m, base frame] and Jacobian (3n, nq) of other ``points`` at
        :attr:`q`, from this state's kinematics."""
        return self.hand.point_kinematics(self.data, points)

    def distances(self, reach: float) -> list[PairDistance]:
        """The self-collision pairs within ``reach`` [m] now, with their signed distances and
        witness points (:meth:`near_pairs`, then :meth:`last_results`)."""
        pairs, _ = self.near_pairs(reach)
        return self.last_results(pairs)

    def near_pairs(self, reach: float) -> tuple[np.ndarray, np.ndarray]:
        """The indices of the self-collision pairs within ``reach`` [m] now and their signed
        distances [m], without witness points (:meth:`last_results` reads them). Only the pairs
        that may be within it are computed: those whose distance, when last computed, less the
        most their links can have moved since (a bound from the joints' changes,
        :attr:`CollisionModel.sweep`), is under ``reach``; so no pair closer than ``reach`` is
        left out."""
        if self.collision is None or self.geometry_data is None:
            return np.zeros(0, dtype=np.int64), np.zeros(0)
        unsure = self.unsure_pairs(self.q, reach)
        d = self.collision.distance_values(self.geometry_data, unsure)
        self._last[unsure] = d
        self._ref_q[unsure] = self.q
        within = d < reach
        return unsure[within], d[within]

    def last_results(self, pairs: Sequence[int] | np.ndarray) -> list[PairDistance]:
        """The pairs' distances and witness points as last computed (by :meth:`near_pairs`,
        :meth:`distances` or :meth:`pair_distances`, at the state's configuration then)."""
        if self.collision is None or self.geometry_data is None:
            return []
        return self.collision.last_results(self.geometry_data, pairs)

    def pairs_moving_beyond(
        self, pairs: np.ndarray, step: np.ndarray, room: np.ndarray, skip: np.ndarray
    ) -> np.ndarray:
        """The indices k (into ``pairs``, ``skip[k]`` False) of the pairs whose distance may
        change by more than ``room[k]`` [m] for the joint change ``step`` (nq,) [rad] (the broad
        phase's bound, :attr:`CollisionModel.sweep`); none without collision geometry."""
        if self.collision is None:
            return np.zeros(0, dtype=np.int64)
        return kernels.pairs_moving_beyond(
            step, pairs, skip, room, self._first, self._second, self.collision.sweep
        )

    def unsure_pairs(self, q: np.ndarray, reach: float) -> np.ndarray:
        """The indices of the pairs that may be within ``reach`` [m] at ``q`` (float (nq,)):
        those whose distance when last computed by :meth:`distances`, less the most their links
        can have moved since (:attr:`CollisionModel.sweep`), is under ``reach``; none without
        collision geometry."""
        if self.collision is None:
            return np.zeros(0, dtype=np.int64)
        return kernels.unsure_pairs(
            q, self._ref_q, self._last, self._first, self._second, self.collision.sweep,
            float(reach),
        )  # fmt: skip

    def touching(self, pairs: Sequence[int]) -> bool:
        """Whether any of the collision pairs ``pairs`` (their indices) overlaps now."""
        if self.collision is None or self.geometry_data is None:
            return False
        return self.collision.touching(self.geometry_data, pairs)

    def distance_values(self, pairs: Sequence[int]) -> np.ndarray:
        """The signed distances [m] now of the collision pairs ``pairs`` (their indices), without
        witness points (cheaper: the check of a step needs only these)."""
        if self.collision is None or self.geometry_data is None:
            return np.zeros(0)
        return self.collision.distance_values(self.geometry_data, pairs)

    def pair_distances(self, pairs: Sequence[int]) -> list[PairDistance]:
        """The signed distances now of the collision pairs ``pairs`` (their indices)."""
        if self.collision is None or self.geometry_data is None:
            return []
        return self.collision.pair_distances(self.geometry_data, pairs)

    def distance_jacobian(self, pd: PairDistance) -> np.ndarray:
        """d(distance)/dq (nq,) of a pair at its witness points: ``n^T (J_b(p_b) - J_a(p_a))``
        in the hand's joint order (each witness point fixed on its geometry)."""
        return self.distance_jacobians([pd])[0]

    def distance_jacobians(self, pairs: Sequence[PairDistance]) -> np.ndarray:
        """:meth:`distance_jacobian` of several pairs at once, rows (k, nq)."""
        assert self.collision is not None
        model = self.collision
        first = np.array([model.pairs[pd.pair][0] for pd in pairs], dtype=np.int64)
        second = np.array([model.pairs[pd.pair][1] for pd in pairs], dtype=np.int64)
        rows = kernels.distance_rows(
            self.data.J.reshape(6, -1), model.supports[first], model.supports[second],
            np.array([pd.point_a for pd in pairs]), np.array([pd.point_b for pd in pairs]),
            np.array([pd.normal for pd in pairs]),
        )  # fmt: skip
        return rows @ self.hand.velocity_coupling
