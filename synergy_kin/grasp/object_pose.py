"""A default pose for the object a hand closes on: :func:`default_object_pose`.

The object is centred on the centroid of the hand's reference points (its fingertips) at the
closed posture (the start moved far along the synergy direction, clipped to the limits), then
moved out of the palm along the palm's normal (the common hand frame's -z) in millimetre steps
until it clears the hand at the start by the contact tolerance: there the fingers close on it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import ConfigurationError
from synergy_kin.grasp.closing import CONTACT_TOLERANCE
from synergy_kin.grasp.object_scene import ObjectScene
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.synergy_field import joint_direction, synergy_matrix

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["default_object_pose"]

#: The step [m] and the farthest distance [m] of the search out of the palm.
SEARCH_STEP = 1e-3
SEARCH_REACH = 0.3


def default_object_pose(
    hand: Hand,
    obj: GraspObject,
    synergies: object,
    direction: ArrayLike | float = 1.0,
    *,
    start: ArrayLike | None = None,
    tolerance: float = CONTACT_TOLERANCE,
) -> tuple[GraspObject, str]:
    """``obj`` (its orientation kept) moved where the hand's fingers close, and a note saying
    where.

    Parameters
    ----------
    hand, obj, synergies, direction, start, tolerance
        As :func:`synergy_kin.grasp.closing.close_hand`.

    Returns
    -------
    (GraspObject, str)
        The object at its default pose, and a one-line note of it.

    Raises
    ------
    ConfigurationError
        No pose within :data:`SEARCH_REACH` of the palm clears the hand at the start.
    """
    S = synergy_matrix(hand, synergies)
    qdot = joint_direction(S, np.atleast_1d(direction))
    q0 = hand.as_configuration(hand.start if start is None else np.asarray(start, dtype=float))
    # far enough along the direction that every moving joint reaches a limit
    span = float(np.max(hand.upper - hand.lower))
    scale = np.abs(qdot).max()
    closed = hand.clip(q0 + qdot * (span / scale if scale > 0 else 0.0))
    centroid = hand.positions(closed).mean(axis=0)
    out_of_palm = hand.hand_frame.T @ np.array([0.0, 0.0, -1.0])  # the palm faces -z (common)
    scene = ObjectScene(hand, obj)
    scene.place(q0)
    everything = np.arange(len(scene.objects))
    for s in np.arange(0.0, SEARCH_REACH, SEARCH_STEP):
        moved = obj.moved((obj.rotation, centroid + s * out_of_palm))
        scene.move_object(moved)
        if scene.distances(everything, tolerance).min() > tolerance:
            c = moved.center
            note = (
                f"object centred at ({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}) m, hand base frame: the "
                f"fingertips' centroid at the closed posture, {s * 1e3:.0f} mm out of the palm "
                "to clear the hand at the start (give --object-pose to choose)"
            )
            return moved, note
    raise ConfigurationError(
        f"no object pose clears {hand.name} at the start within {SEARCH_REACH} m of the palm; "
        "give --object-pose or a smaller object"
    )
