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

A grasp is *formed* when at least two of the fingers and the palm touch; whether it resists
every wrench is for the Ferrari–Canny ε (:mod:`synergy_kin.grasp.epsilon`) to say.

Units are SI: metres, radians; points and normals in the hand's base frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from synergy_kin.errors import ConfigurationError, SynergyError
from synergy_kin.grasp._checks import FloatArray, _freeze
from synergy_kin.grasp.shapes import ObjectShape
from synergy_kin.hands.collision import GJK_TOLERANCE

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = [
    "CONTACT_TOLERANCE",
    "Closure",
    "FixedSynergies",
    "SynergyField",
    "GeometricContacts",
    "ObjectScene",
    "close_hand",
    "joint_direction",
    "synergy_field",
    "synergy_matrix",
]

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
        _freeze(self, ("points", "normals", "distances"))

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
    object : ObjectShape
    tolerance : float
        The contact tolerance [m].
    """

    q: FloatArray
    joints: tuple[str, ...]
    contacts: GeometricContacts
    touched: tuple[bool, ...]
    steps: int
    formed: bool
    object: ObjectShape
    tolerance: float

    def __post_init__(self) -> None:
        _freeze(self, ("q",))


def synergy_matrix(hand: Hand, synergies: Any) -> np.ndarray:
    """S (nq, k) of ``hand`` from an array or a :class:`~synergy_kin.SynergyBasis` (put in the
    hand's joint order)."""
    if hasattr(synergies, "for_hand"):
        S = np.asarray(synergies.for_hand(hand).S, dtype=float)
    else:
        S = np.asarray(synergies, dtype=float)
    if S.ndim == 1:
        S = S.reshape(-1, 1)
    if S.ndim != 2 or S.shape[0] != hand.nq or not np.all(np.isfinite(S)):
        raise SynergyError(
            f"the synergy matrix has shape {S.shape}, expected ({hand.nq}, k) finite values for "
            f"{hand.name}: one row per joint in the hand's order"
        )
    return S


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


class ObjectScene:
    """The hand's collision geometries and the object in Pinocchio's world frame, with the
    signed distances of coal."""

    def __init__(self, hand: Hand, obj: ObjectShape) -> None:
        self.hand = hand
        self.collision = hand.collision_model()
        model = self.collision.geometry
        self.objects = list(model.geometryObjects)
        self.data = hand.model.createData()
        self.geometry_data = pin.GeometryData(model)
        # the hand's base frame in Pinocchio's world (not the identity for a hand cut out of a
        # larger model at a root link)
        self.base_rot, self.base_pos = hand.base_pose
        self.shape = obj.coal_geometry()
        self.object_radius = obj.radius
        self.move_object(obj)
        self.request = coal.DistanceRequest()
        self.request.enable_signed_distance = True
        self.request.gjk_tolerance = GJK_TOLERANCE
        self.result = coal.DistanceResult()
        C = np.abs(hand.velocity_coupling)
        #: the hand's joints that move each geometry (G, nq)
        self.moved_by = (self.collision.supports.astype(float) @ C) > 0
        self.queries = 0

    def move_object(self, obj: ObjectShape) -> None:
        """Put the object (the same shape) at ``obj``'s pose."""
        centre = self.base_rot @ obj.center + self.base_pos
        self.placement = pin.SE3(self.base_rot @ obj.rotation, centre)
        self.object_centre = self.placement.translation.copy()

    def place(self, q: np.ndarray) -> None:
        """Put the hand's geometries at ``q`` (hand order)."""
        hand = self.hand
        q_pin = hand.to_pinocchio_unchecked(q)
        pin.updateGeometryPlacements(
            hand.model, self.data, self.collision.geometry, self.geometry_data, q_pin
        )

    def lower_bounds(self, geometries: np.ndarray) -> np.ndarray:
        """A lower bound on each geometry's distance to the object [m]: the distance of their
        bounding spheres (a query costs far more than this)."""
        oMg = self.geometry_data.oMg
        centres = np.array([oMg[int(g)].translation for g in geometries]).reshape(-1, 3)
        gap = np.linalg.norm(centres - self.object_centre, axis=1)
        return gap - self.collision.radius[geometries] - self.object_radius

    def distance(self, g: int) -> float:
        """The signed distance of geometry ``g`` to the object [m] (coal; negative: depth)."""
        self.result.clear()
        self.queries += 1
        return float(
            coal.distance(self.objects[g].geometry, self.geometry_data.oMg[g], self.shape,
                          self.placement, self.request, self.result)
        )  # fmt: skip

    def distances(self, geometries: np.ndarray, reach: float) -> np.ndarray:
        """Each geometry's signed distance, exact where it may be within ``reach``, else its
        lower bound (> ``reach``)."""
        d = self.lower_bounds(geometries)
        for i in np.flatnonzero(d <= reach):
            d[i] = self.distance(int(geometries[i]))
        return d

    def witness(self, g: int) -> tuple[float, np.ndarray, np.ndarray]:
        """Distance, the witness point on the object and the normal into it (base frame)."""
        d = self.distance(g)
        # coal's normal goes from the first shape (the link) to the second (the object)
        point = self.base_rot.T @ (np.asarray(self.result.getNearestPoint2()) - self.base_pos)
        normal = self.base_rot.T @ np.asarray(self.result.normal)
        return d, point, normal / np.linalg.norm(normal)


def close_hand(
    hand: Hand,
    obj: ObjectShape,
    synergies: Any,
    direction: ArrayLike | float = 1.0,
    *,
    start: ArrayLike | None = None,
    step: float = STEP,
    tolerance: float = CONTACT_TOLERANCE,
    max_steps: int = 10_000,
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
        along the closure (:class:`~synergy_kin.grasp.remapped.RemappedSynergies`).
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

    Returns
    -------
    Closure
        ``formed`` is False (no exception) for a direction that never touches the object.

    Raises
    ------
    ConfigurationError
        The object overlaps a link at the start (deeper than ``tolerance``), or a bad start.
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
    scene = ObjectScene(hand, obj)
    n_geometries = len(scene.objects)
    lower, upper = hand.lower, hand.upper
    qdot = field.joint_rates(q, direction)
    free = np.ones(hand.nq, dtype=bool)  # the joints no touch has frozen
    touched = np.zeros(n_geometries, dtype=bool)
    found: list[tuple[int, float, np.ndarray, np.ndarray]] = []

    def touch(geometries: Sequence[int]) -> None:
        """Record the contacts of ``geometries`` (placed now) and freeze their joints."""
        for g in geometries:
            d, point, normal = scene.witness(int(g))
            found.append((int(g), d, point, normal))
            touched[g] = True
            free[scene.moved_by[g]] = False

    scene.place(q)
    everything = np.arange(n_geometries)
    d0 = scene.distances(everything, tolerance)
    if np.any(d0 < -tolerance):
        g = int(everything[np.argmin(d0)])
        raise ConfigurationError(
            f"the object starts inside the hand at link {_link_name(hand, scene, g)} "
            f"({-d0.min() * 1e3:.1f} mm deep); move it (--object-pose) or shrink it"
        )
    touch([int(g) for g in everything[d0 <= tolerance]])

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
        # the geometries this step moves and that have not touched (the others stay put)
        moving = everything[~touched & scene.moved_by[:, active].any(axis=1)]
        steps += 1
        scene.place(target)
        d = scene.distances(moving, tolerance)
        if not np.any(d <= tolerance):
            q = target
            field.advance(amount, direction)
            continue
        # bisect the step: t = 1 touches (some d <= tolerance); look for a t at which the
        # closest moving geometry lies in [0, tolerance]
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
            raise ConfigurationError(
                f"the closure of {hand.name} cannot place link "
                f"{_link_name(hand, scene, int(moving[np.argmin(d_hi)]))} on the object within "
                f"{tolerance} m; give a smaller step"
            )
        q = q + hi * (target - q)
        field.advance(hi * amount, direction)
        scene.place(q)
        touch([int(g) for g in moving[d_hi <= tolerance]])
    q = hand.clip(q)
    return _closure(hand, scene, obj, q, found, steps, tolerance)


def _link_name(hand: Hand, scene: ObjectScene, g: int) -> str:
    """The link (body frame) a geometry is attached to."""
    return str(hand.model.frames[scene.objects[g].parentFrame].name)


def _closure(
    hand: Hand,
    scene: ObjectScene,
    obj: ObjectShape,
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
