"""Mapped synergies recomputed along a closure: :class:`RemappedSynergies`.

The paper maps the human hand's synergy motion onto the robot's at every configuration
(eq. 19, ``q̇_r = J_r^# A_r K_c A_h^# J_h S_h ż``, recomputed along the motion), not once: a
robot closing along the matrix ``S_r`` mapped at its start follows a direction that is only
right there. :class:`RemappedSynergies` gives :func:`synergy_kin.grasp.closing.close_hand` the
map at the current configurations instead: the paradigmatic hand moves along its own synergies
``q̇_h = S_h ż`` (clipped to its limits) by the same synergy amount as the robot, and each step
the robot's joint rates are ``S_r(q_h, q_r) ż`` from a :class:`~synergy_kin.Mapper`. A link
that touches freezes the robot's joints as for a fixed matrix; the human hand keeps closing,
and with it the map the free fingers follow.
"""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import SynergyError
from synergy_kin.mapping.mapper import Mapper

__all__ = ["RemappedSynergies"]


class RemappedSynergies:
    """The robot's synergy matrix mapped at the current configurations of both hands.

    Parameters
    ----------
    mapper
        The mapping (its human hand, robot hand, method, solver, synergies); both hands start
        at its current configurations (``mapper.q_h``, ``mapper.q_r``), and the closure's
        start must be the robot's.
    """

    def __init__(self, mapper: Mapper) -> None:
        self.mapper = mapper
        self.q_h0 = np.array(mapper.q_h, dtype=float)
        self.q_h = self.q_h0.copy()
        self.human = mapper.human

    def reset(self) -> None:
        """The human hand back at its start (a closure begins with it)."""
        self.q_h = self.q_h0.copy()

    @property
    def nz(self) -> int:
        """Number of synergies mapped."""
        return self.mapper.nz

    def matrix(self, q_r: np.ndarray) -> np.ndarray:
        """S_r (robot nq, nz) with the robot at ``q_r`` and the human where the closure has
        brought it."""
        self.mapper.set_configuration(self.q_h, q_r)
        return np.asarray(self.mapper.synergy_matrix())

    def human_rates(self, direction: np.ndarray) -> np.ndarray:
        """The human hand's joint rates ``S_h @ direction``, nil for a joint at the limit it
        moves toward (the human hand stops there; when it has stopped, so has the robot)."""
        d = np.asarray(direction, dtype=float).reshape(-1)
        if d.shape != (self.nz,) or not np.all(np.isfinite(d)):
            raise SynergyError(
                f"the synergy direction has {d.size} values, expected {self.nz} finite ones "
                "(one per mapped synergy)"
            )
        rates = self.mapper.S_h @ d
        human, q = self.human, self.q_h
        stopped = ((q >= human.upper) & (rates > 0)) | ((q <= human.lower) & (rates < 0))
        return np.where(stopped, 0.0, rates)

    def joint_rates(self, q_r: np.ndarray, direction: np.ndarray) -> np.ndarray:
        """The robot's joint rates (nq,) for the synergy ``direction`` (nz,) at ``q_r``: the
        map at both hands' configurations of the human's rates."""
        rates = self.human_rates(direction)
        self.mapper.set_configuration(self.q_h, q_r)
        return np.asarray(self.mapper.joint_velocity_map() @ rates)

    def advance(self, amount: float, direction: np.ndarray) -> None:
        """Move the human hand by ``amount`` along its synergy ``direction`` (the amount the
        robot moved along its own mapped one), within its limits."""
        self.q_h = self.human.clip(self.q_h + amount * self.human_rates(direction))
