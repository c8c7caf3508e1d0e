"""The object pose a hand grasps best: :func:`search_object_pose`.

The default pose (:func:`synergy_kin.grasp.object_pose.default_object_pose`) follows one rule,
and a closure from it may touch with one finger only or miss the object. The search closes the
hand on the object at that pose and at ``n - 1`` others about it, and keeps the best grasp:
force closure first (the larger Ferrari–Canny ε), then the more fingers touching, then the more
contacts; the default pose wins a tie, so the search never returns a worse grasp than it.

The other poses are the default one moved by up to the object's size plus a quarter of the
hand's closed span, along the palm's normal (outward only: inward it overlaps the palm) and in
the palm's plane, drawn from a seeded generator (the same search each run); a pose where the
object overlaps the hand at its start is skipped.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import ConfigurationError
from synergy_kin.grasp.closing import (
    CONTACT_TOLERANCE,
    STEP,
    Closure,
    close_hand,
)
from synergy_kin.grasp.epsilon import ferrari_canny
from synergy_kin.grasp.object_pose import default_object_pose
from synergy_kin.grasp.object_scene import ObjectScene
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.synergy_field import synergy_field

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["PoseSearch", "search_object_pose"]


@dataclass(frozen=True)
class PoseSearch:
    """The best of the poses tried.

    Attributes
    ----------
    object : GraspObject
        The object at the best pose.
    closure : Closure
        The hand closed on it.
    epsilon : float
        Its Ferrari–Canny ε (0 without force closure).
    tried : int
        Poses closed on (the default one included; overlapping ones are not counted).
    default_epsilon : float
        ε at the default pose, for comparison.
    """

    object: GraspObject
    closure: Closure
    epsilon: float
    tried: int
    default_epsilon: float


def _score(closure: Closure, epsilon: float) -> tuple[float, int, int]:
    return (epsilon, int(np.sum(closure.touched)), closure.contacts.n)


def _epsilon(closure: Closure, mu: float, edges: int) -> float:
    c = closure.contacts
    if c.n == 0:
        return 0.0
    obj = closure.object
    quality = ferrari_canny(c.points, c.normals, obj.center, mu=mu, edges=edges, length=obj.radius)
    return float(quality.epsilon)


def search_object_pose(
    hand: Hand,
    obj: GraspObject,
    synergies: Any,
    direction: ArrayLike | float = 1.0,
    n: int = 32,
    *,
    mu: float = 0.5,
    edges: int = 8,
    start: ArrayLike | None = None,
    step: float = STEP,
    tolerance: float = CONTACT_TOLERANCE,
    seed: int = 0,
) -> PoseSearch:
    """Close ``hand`` on ``obj`` (its orientation kept) at ``n`` poses and keep the best grasp
    (see the module documentation).

    Parameters
    ----------
    hand, obj, synergies, direction, start, step, tolerance
        As :func:`synergy_kin.grasp.closing.close_hand` (``synergies`` as there, a field
        included: the default pose is placed with its matrix at the start, and it is left at
        the end of the closure returned).
    n
        Poses to try, the default one included (>= 1).
    mu, edges
        The friction coefficient and cone edges of the ε that ranks them.
    seed
        Of the generator that draws the poses.

    Raises
    ------
    ConfigurationError
        ``n`` < 1, or no pose clears the hand at the start
        (:func:`~synergy_kin.grasp.object_pose.default_object_pose`).
    """
    if int(n) != n or n < 1:
        raise ConfigurationError(f"the pose search needs n >= 1 poses, got {n!r}")
    field = synergy_field(hand, synergies)
    q0 = hand.as_configuration(hand.start if start is None else np.asarray(start, dtype=float))
    field.reset()
    first, _ = default_object_pose(
        hand, obj, field.matrix(q0), direction, start=q0, tolerance=tolerance
    )

    def close(candidate: GraspObject) -> tuple[Closure, float]:
        closure = close_hand(hand, candidate, field, direction, start=q0, step=step,
                             tolerance=tolerance)  # fmt: skip
        return closure, _epsilon(closure, mu, edges)

    best_closure, best_eps = close(first)
    best, default_eps, tried = first, best_eps, 1
    frame = hand.hand_frame.T  # columns: the common frame's axes in the base frame
    span = float(np.ptp(hand.positions(q0), axis=0).max())
    reach = obj.radius + 0.25 * span
    rng = np.random.default_rng(seed)
    scene = ObjectScene(hand, obj)
    scene.place(q0)
    everything = np.arange(len(scene.objects))
    last = first
    for _ in range(int(n) - 1):
        offset = rng.uniform(-1.0, 1.0, 3) * reach
        offset[2] = -abs(offset[2])  # out of the palm: the common frame's -z
        candidate = first.moved((first.rotation, first.center + frame @ offset))
        scene.move_object(candidate)
        if scene.distances(everything, tolerance).min() < -tolerance:
            continue  # it overlaps the hand at the start
        closure, eps = close(candidate)
        tried += 1
        last = candidate
        if _score(closure, eps) > _score(best_closure, best_eps):
            best, best_closure, best_eps = candidate, closure, eps
    if last is not best:  # a field that follows the closure ends where the returned one does
        best_closure, best_eps = close(best)
    return PoseSearch(best, best_closure, best_eps, tried, default_eps)
