"""What a closure moves along: a synergy matrix in the hand's joint order
(:func:`synergy_matrix`), fixed (:class:`FixedSynergies`) or mapped anew at every step
(:class:`SynergyField`, :class:`synergy_kin.grasp.remapped.RemappedSynergies`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import SynergyError
from synergy_kin.synergies.arrays import synergy_arrays

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["FixedSynergies", "SynergyField", "joint_direction", "synergy_field", "synergy_matrix"]


def synergy_matrix(hand: Hand, synergies: Any) -> np.ndarray:
    """S (nq, k) of ``hand`` from an array or a :class:`~synergy_kin.SynergyBasis` (put in the
    hand's joint order): :func:`synergy_kin.synergies.arrays.synergy_arrays`."""
    return synergy_arrays(synergies, hand)[0]


def joint_direction(S: np.ndarray, direction: ArrayLike) -> np.ndarray:
    """The joint direction ``S @ direction`` (nq,) from a direction in synergy space."""
    d = np.asarray(direction, dtype=float).reshape(-1)
    if d.shape != (S.shape[1],) or not np.all(np.isfinite(d)):
        raise SynergyError(
            f"the synergy direction has {d.size} values, expected {S.shape[1]} finite ones (one "
            "per column of the synergy matrix)"
        )
    return S @ d


@runtime_checkable
class SynergyField(Protocol):
    """What a closure moves along: joint rates for a synergy direction at each configuration
    (a fixed matrix, :class:`FixedSynergies`; or one mapped anew at every step,
    :class:`synergy_kin.grasp.remapped.RemappedSynergies`)."""

    def matrix(self, q: np.ndarray) -> np.ndarray:
        """The synergy matrix (nq, k) with the hand at ``q`` (at the closure's start)."""
        ...

    def joint_rates(self, q: np.ndarray, direction: np.ndarray) -> np.ndarray:
        """The joint rates (nq,) for ``direction`` (k,) with the hand at ``q``."""
        ...

    def advance(self, amount: float, direction: np.ndarray) -> None:
        """The hand moved by ``amount`` along ``direction`` (in synergy units)."""
        ...

    def reset(self) -> None:
        """Back to the start: a closure begins with it, so a field can close again."""
        ...


class FixedSynergies:
    """A synergy matrix S (nq, k) that is the same at every configuration."""

    def __init__(self, S: np.ndarray) -> None:
        self.S = S

    def matrix(self, q: np.ndarray) -> np.ndarray:
        """S."""
        return self.S

    def joint_rates(self, q: np.ndarray, direction: np.ndarray) -> np.ndarray:
        """``S @ direction``, checked."""
        return joint_direction(self.S, direction)

    def advance(self, amount: float, direction: np.ndarray) -> None:
        """Nothing to follow."""

    def reset(self) -> None:
        """Nothing to forget."""


def synergy_field(hand: Hand, synergies: Any) -> SynergyField:
    """``synergies`` as a :class:`SynergyField`: a field itself, else a fixed matrix (an
    array or a basis, :func:`synergy_matrix`)."""
    if isinstance(synergies, SynergyField):
        return synergies
    return FixedSynergies(synergy_matrix(hand, synergies))
