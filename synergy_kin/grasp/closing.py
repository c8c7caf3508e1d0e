"""Closing a hand on an object along a synergy direction: :func:`close_hand` and its
:class:`Closure`.

The hand moves from its start along ``q̇ = S @ direction`` in joint steps of at most ``step``.
Every collision geometry of the hand (:meth:`synergy_kin.Hand.collision_model`: the URDF's, or
capsules fitted to the visual geometry) is checked against the object with coal's signed
distance (GJK/EPA). When a geometry comes within ``tolerance`` of the object it touches: the step
is bisected until its distance lies in ``[0, tolerance]``, its witness point on the object and
the normal there become a contact, and the joints that move it (every joint from the palm to
its link, through the hand's coupling) freeze, as SynGrasp's ``SGcloseHand`` stops a finger's
joints up to the link in contact. The other joints keep closing (a finger touching with a
proximal link wraps its distal links on), until no joint can move: each is frozen or at the
limit it moves toward (after every finger touches, its distal joints may still wrap on; the
loop ends when nothing moves). Joint values are always within the limits, and at the end no
geometry is closer than ``-tolerance`` to the object: every accepted step has all the moving
geometries' distances >= 0 (coal's), and a start may touch the object at most ``tolerance``
deep.

The same loop closes toward a posture rather than to the limits (``stops``: where each joint
stops) and lets pairs of the hand's own geometries stop a finger as the object does (``between``:
a finger closing onto the palm or the thumb; a pair that overlaps at the start is not watched),
without contacts: the posture corpus of the default synergies is made this way.

A grasp is *formed* when at least two of the fingers and the palm touch; whether it resists
every wrench is for the Ferrari–Canny ε (:mod:`synergy_kin.grasp.epsilon`) to say.

Units are SI: metres, radians; points and normals in the hand's base frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.errors import ConfigurationError
from synergy_kin.grasp._checks import FloatArray, freeze
from synergy_kin.grasp.object_scene import ObjectScene
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.synergy_field import synergy_field

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["CONTACT_TOLERANCE", "STEP", "Closure", "GeometricContacts", "close_hand"]

#: Default contact tolerance [m]: a geometry this close to the object touches it.
CONTACT_TOLERANCE = 1e-3
#: Default largest joint step [rad] (a link 0.1 m from its joint moves by at most 2 mm).
STEP = 0.02
#: A joint whose rate is below this fraction of the fastest does not move (round-off).
ZERO_RTOL = 1e-9
#: Bisections of a step at a touch; each halves the interval, so 60 reach any float's precision
#: and the interval of distances ``[0, tolerance]`` is found long before for a continuous path.
MAX_BISECTIONS = 60


@dataclass(frozen=True, eq=False)
class GeometricContacts:
    """The contacts of a closure, one row each, in the order they were made. Arrays read-only.

    Attributes
    ----------
    points : ndarray, (n, 3)
        Witness points on the object's surface [m, hand base frame].
    normals : ndarray, (n, 3)
        Unit normals pointing *into* the object (a pushing finger force has ``f . n > 0``).
    links : tuple of str
        The link of the geometry in contact.
    geometries : tuple of str
        The collision geometry in contact.
    fingers : tuple of int
        Its finger (index into ``hand.tip_frames``), -1 for the palm or a shared link.
    distances : ndarray, (n,)
        Signed distance [m] of the geometry to the object when it touched, in ``[0, tolerance]``
        (``[-tolerance, tolerance]`` for a contact at the start).
    """

    points: FloatArray
    normals: FloatArray
    links: tuple[str, ...]
    geometries: tuple[str, ...]
    fingers: tuple[int, ...]
    distances: FloatArray

    def __post_init__(self) -> None:
        freeze(self, ("points", "normals", "distances"))

    @property
    def n(self) -> int:
        """Number of contacts."""
        return int(self.points.shape[0])


@dataclass(frozen=True, eq=False)
class Closure:
    """The result of :func:`close_hand`. Arrays read-only.

    Attributes
    ----------
    q : ndarray, (nq,)
        The closed configuration [rad], hand joint order.
    joints : tuple of str
        The hand's joint names (the order of ``q``).
    contacts : GeometricContacts
    touched : tuple of bool
        Whether each finger (``hand.tip_frames`` order) touches the object.
    steps : int
        Steps taken (a bisected step counts once).
    formed : bool
        Whether a grasp was formed: the object is touched by at least two of the fingers and the
        palm (one finger alone only pushes it). Its quality is for
        :func:`synergy_kin.grasp.epsilon.ferrari_canny` to say.
    object : GraspObject
    tolerance : float
        The contact tolerance [m].
    """

    q: FloatArray
    joints: tuple[str, ...]
    contacts: GeometricContacts
    touched: tuple[bool, ...]
    steps: int
    formed: bool
    object: GraspObject
    tolerance: float

    def __post_init__(self) -> None:
        freeze(self, ("q",))


def close_hand(
    hand: Hand,
    obj: GraspObject,
    synergies: Any,
    direction: ArrayLike | float = 1.0,
    *,
    start: ArrayLike | None = None,
    step: float = STEP,
    tolerance: float = CONTACT_TOLERANCE,
    max_steps: int = 10_000,
    stops: tuple[ArrayLike, ArrayLike] | None = None,
    between: Sequence[tuple[int, int]] = (),
) -> Closure:
    """Close ``hand`` on ``obj`` along a synergy direction, each link stopping its joints at its
    first touch (see the module documentation).

    Parameters
    ----------
    hand
        The hand (its collision geometry is built on first use).
    obj
        The object, posed in the hand's base frame.
    synergies
        S (nq, k) in the hand's joint order, a :class:`~synergy_kin.SynergyBasis` (its rows
        are matched to the hand's joints), or a :class:`SynergyField` whose joint rates change
        along the closure (:class:`~synergy_kin.grasp.remapped.RemappedSynergies`). An identity
        matrix makes ``direction`` a joint-space direction.
    direction
        The direction in synergy space (k,) (a number for one synergy): ``q̇ = S @ direction``.
    start
        The start configuration [rad] (default ``hand.start``), within the limits.
    step
        The largest joint change of a step [rad].
    tolerance
        Contact tolerance [m]: a geometry closer than this touches; contacts are made at a
        distance in ``[0, tolerance]``.
    max_steps
        A cap on the steps (a closure stops long before on its joint limits).
    stops
        ``(lower, upper)`` [rad, (nq,) each]: where each joint stops, within the joint limits
        (default the limits): a closure toward a posture rather than to the limits.
    between
        Pairs ``(a, b)`` of the hand's own collision geometries (indices into
        ``hand.collision_model().geometry``) that stop the joints moving them when they touch,
        as the object does, without making a contact (a finger closing onto the palm or the
        thumb). A pair already overlapping at the start (a knuckle's shape sunk in the palm's)
        is not watched.

    Returns
    -------
    Closure
        ``formed`` is False (no exception) for a direction that never touches the object.

    Raises
    ------
    ConfigurationError
        The object overlaps a link at the start (deeper than ``tolerance``), a bad start, bad
        stops or pairs.
    SynergyError
        A synergy matrix or direction of the wrong shape.
    """
    if not (np.isfinite(step) and step > 0 and np.isfinite(tolerance) and tolerance > 0):
        raise ConfigurationError(
            f"step {step!r} and tolerance {tolerance!r} must be finite and > 0 (rad, m)"
        )
    field = synergy_field(hand, synergies)
    field.reset()
    direction = np.atleast_1d(np.asarray(direction, dtype=float))
    q0 = hand.start if start is None else np.asarray(start, dtype=float)
    q = hand.as_configuration(q0, check_limits=True, what="start configuration").copy()
    q = hand.clip(q)
    lower, upper = _stops(hand, stops)
    scene = ObjectScene(hand, obj, between)
    n_geometries = len(scene.objects)
    qdot = field.joint_rates(q, direction)
    free = np.ones(hand.nq, dtype=bool)  # the joints no touch has frozen
    touched = np.zeros(scene.n_items, dtype=bool)
    found: list[tuple[int, float, np.ndarray, np.ndarray]] = []

    def touch(items: Sequence[int]) -> None:
        """Record the contacts of ``items`` (placed now) and freeze their joints."""
        for g in items:
            if g < n_geometries:
                d, point, normal = scene.witness(int(g))
                found.append((int(g), d, point, normal))
            touched[g] = True
            free[scene.moved_by[g]] = False

    scene.place(q)
    everything = np.arange(scene.n_items)
    d0 = scene.distances(everything, tolerance)
    sunk = d0[:n_geometries] < -tolerance
    if np.any(sunk):
        g = int(np.argmin(d0[:n_geometries]))
        raise ConfigurationError(
            f"the object starts inside the hand at link {_link_name(hand, scene, g)} "
            f"({-d0[g] * 1e3:.1f} mm deep); move it (--object-pose) or shrink it"
        )
    # the hand's own pairs that overlap at the start stay overlapped: not watched
    watched = np.ones(scene.n_items, dtype=bool)
    watched[n_geometries:] = d0[n_geometries:] >= 0.0
    touch([int(g) for g in everything[watched & (d0 <= tolerance)]])

    steps = 0
    while steps < max_steps:
        if steps:
            qdot = field.joint_rates(q, direction)
        # a component at round-off level (a mapped synergy's numerical zero) does not move:
        # once the others stop, the normalised step would drive it to its limit
        moves = np.abs(qdot) > ZERO_RTOL * np.abs(qdot).max(initial=0.0)
        active = free & moves & ~((q >= upper) & (qdot > 0)) & ~((q <= lower) & (qdot < 0))
        if not active.any():
            break
        v = np.where(active, qdot, 0.0)
        amount = step / np.abs(v).max()  # along the direction, in synergy units
        target = np.clip(q + amount * v, lower, upper)
        # the items this step moves and that have not touched (the others stay put)
        moving = everything[watched & ~touched & scene.moved_by[:, active].any(axis=1)]
        steps += 1
        scene.place(target)
        d = scene.distances(moving, tolerance)
        if not np.any(d <= tolerance):
            q = target
            field.advance(amount, direction)
            continue
        # bisect the step: t = 1 touches (some d <= tolerance); look for a t at which the
        # closest moving item lies in [0, tolerance]
        lo, hi, d_hi = 0.0, 1.0, d
        for _ in range(MAX_BISECTIONS):
            if d_hi.min() >= 0.0:
                break
            mid = 0.5 * (lo + hi)
            scene.place(q + mid * (target - q))
            d_mid = scene.distances(moving, tolerance)
            if np.any(d_mid <= tolerance):
                hi, d_hi = mid, d_mid
            else:
                lo = mid
        if d_hi.min() < -tolerance:  # a distance that jumps (not seen with convex shapes)
            g = int(moving[np.argmin(d_hi)])
            if g >= n_geometries:  # a pair of the hand's: name its first link
                g = int(scene.pairs[g - n_geometries, 0])
            link = _link_name(hand, scene, g)
            raise ConfigurationError(
                f"the closure of {hand.name} cannot place link {link} on what it touches within "
                f"{tolerance} m; give a smaller step"
            )
        q = q + hi * (target - q)
        field.advance(hi * amount, direction)
        scene.place(q)
        touch([int(g) for g in moving[d_hi <= tolerance]])
    q = hand.clip(q)
    return _closure(hand, scene, obj, q, found, steps, tolerance)


def _stops(hand: Hand, stops: tuple[ArrayLike, ArrayLike] | None) -> tuple[np.ndarray, np.ndarray]:
    """The joint values (lower, upper) [rad] a closure stops at: the limits, or ``stops``
    within them."""
    if stops is None:
        return hand.lower, hand.upper
    try:
        lower, upper = (np.asarray(v, dtype=float).reshape(hand.nq) for v in stops)
    except (TypeError, ValueError):
        raise ConfigurationError(
            f"stops must be two arrays (lower, upper) of {hand.nq} joint values [rad]"
        ) from None
    if (
        not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper)))
        or np.any(lower > upper)
        or np.any(lower < hand.lower)
        or np.any(upper > hand.upper)
    ):
        raise ConfigurationError(
            f"stops must be finite, lower <= upper, within {hand.name}'s joint limits [rad]"
        )
    return lower, upper


def _link_name(hand: Hand, scene: ObjectScene, g: int) -> str:
    """The link (body frame) a geometry is attached to."""
    return str(hand.model.frames[scene.objects[g].parentFrame].name)


def _closure(
    hand: Hand,
    scene: ObjectScene,
    obj: GraspObject,
    q: np.ndarray,
    found: list[tuple[int, float, np.ndarray, np.ndarray]],
    steps: int,
    tolerance: float,
) -> Closure:
    """The :class:`Closure` of the contacts ``found`` as ``(geometry, distance, point,
    normal)``."""
    finger = scene.collision.finger
    geoms = [g for g, *_ in found]
    contacts = GeometricContacts(
        points=np.array([p for *_, p, _ in found], dtype=float).reshape(-1, 3),
        normals=np.array([n for *_, n in found], dtype=float).reshape(-1, 3),
        links=tuple(_link_name(hand, scene, g) for g in geoms),
        geometries=tuple(scene.objects[g].name for g in geoms),
        fingers=tuple(int(finger[g]) for g in geoms),
        distances=np.array([d for _, d, *_ in found], dtype=float),
    )
    touched = tuple(k in contacts.fingers for k in range(len(hand.tip_frames)))
    # a grasp needs the object pressed from two sides: two fingers, or a finger and the palm
    formed = len(set(contacts.fingers)) >= 2
    return Closure(q, tuple(hand.joint_names), contacts, touched, steps, formed, obj, tolerance)
