"""Simulated grasp postures of the paradigmatic hand: the corpus of the default synergies.

The project's default synergy basis (:func:`synergy_kin.synergies.default_synergies`) is the PCA of
the postures this module generates: the paradigmatic hand closing around spheres, cubes, bars and
cylinders of graded sizes and positions in front of its palm. Nothing here is measured human data:
it is a deterministic simulation (no random numbers), rerun by
``python scripts/build_default_synergies.py``.

One grasp (:func:`grasp_object`)
--------------------------------
1. **Pre-shape.** The long fingers are straight and abducted (joint 1): by a spread that grows
   with the object's radius for round objects (spheres, upright cylinders) and stays small for
   objects whose graspable side is straight (bars and cylinders lying across the fingers), plus a
   turn toward the object for a finger whose base is beside it. The thumb is opposed: joint 1 turns
   its flexion plane toward the object (within :data:`THUMB_AIM_RANGE`), joint 2 points it down
   from the palm, its distal joints open (:data:`THUMB_PRESHAPE`).
2. **Placement.** The object sits below the palm at its nominal ``(x, y)`` and is raised as close
   to the palm as its ``gap`` to the pre-shaped fingers and palm allows (a few millimetres: a power
   grasp against the hand; more: a grasp further out). The thumb then opens further
   (toward :data:`THUMB_OPEN`) until it is :data:`THUMB_CLEARANCE` away from the object.
3. **The thumb closes** on the straight joint-space line from its pre-shape through the posture
   that brings its tip nearest the object's centre (least squares within the joint limits),
   continued to the joint limits, until it touches the object.
4. **The long fingers close**, all together, from straight toward the fist (the upper limits of
   the flexion joints, abduction kept). When a phalanx touches the object, the thumb or the palm,
   the joints proximal to it stop and the distal ones go on, so that the finger wraps around the
   object as an under-actuated finger does. A finger that misses the object closes, on the same
   path, only as far as its nearest neighbour that touches it (the same fraction of the way to
   the fist, in summed flexion): fingers are enslaved to their neighbours.

A grasp is kept when the thumb and at least :data:`MIN_FINGERS` long fingers touch the object
(:attr:`Grasp.contacts`); :attr:`PostureCorpus.dropped` lists the others with the reason.

Each closing motion is :func:`synergy_kin.grasp.close_hand` (joint steps of :data:`STEP`, the
first touch bisected), on the hand's own collision geometry (the URDF's spheres and cylinders)
with signed distances from coal (GJK/EPA): a closing finger stops within
:data:`CONTACT_RESOLUTION` of what it touches, a finger in contact is within :data:`CONTACT_TOL`
of the object and nothing penetrates it. Every joint value is within the limits. Units: metres,
radians.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from synergy_kin.errors import SynergyError
from synergy_kin.grasp.closing import close_hand
from synergy_kin.grasp.object_scene import ObjectScene
from synergy_kin.grasp.objects import GraspObject, pose_from_xyz_rpy

__all__ = [
    "CORPUS_KINDS",
    "FINGERS",
    "CorpusObject",
    "Grasp",
    "PostureCorpus",
    "corpus_objects",
    "grasp_object",
    "generate_corpus",
]

#: The kinds of object in the corpus.
CORPUS_KINDS: tuple[str, ...] = ("sphere", "cylinder", "box")
#: Finger names in the paradigmatic hand's order; finger ``f`` has joints ``f_j1`` .. ``f_j4``.
FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")
#: Abduction of index, middle, ring, little per unit of spread: the index toward the thumb (+).
SPREAD_PATTERN = (1.0, 0.35, -0.35, -1.0)
#: Spread [rad]: BASE_SPREAD, plus SPREAD_PER_RADIUS [rad/m] x radius for round objects.
BASE_SPREAD = 0.04
SPREAD_PER_RADIUS = 9.0
#: A finger whose base is a lateral distance d beside the object turns by atan(d / AIM_REACH).
AIM_REACH = 0.08
#: Range of the thumb's pre-shape joint 1 [rad], which turns its flexion plane toward the object.
THUMB_AIM_RANGE = (-1.0, -0.6)
#: Thumb pre-shape, joints 2-4 [rad]: pointing down from the palm, the distal joints opened.
THUMB_PRESHAPE = (1.57, 0.3, 0.0)
#: Joints 2-4 [rad] toward which the thumb opens when its pre-shape is too near the object.
THUMB_OPEN = (2.1, 0.7, 0.0)
#: Distance between the opened thumb and the object before the thumb closes [m].
THUMB_CLEARANCE = 0.004
#: Pull of the thumb's target posture toward its pre-shape [per rad, against tip error per cm].
THUMB_REGULARISATION = 0.3
#: Largest joint step of a closing motion [rad] (the fingertips move by a few millimetres).
STEP = 0.02
#: A closing finger stops within this distance of what it touches [m] (the closure's tolerance).
CONTACT_RESOLUTION = 1e-7
#: A finger touches the object when its signed distance to it is below this [m].
CONTACT_TOL = 1e-5
#: Long fingers that must touch the object, besides the thumb, for a grasp to be kept.
MIN_FINGERS = 2
#: An object that cannot be placed above this height is dropped [m].
LOWEST_PLACEMENT = -0.09


@dataclass(frozen=True)
class CorpusObject:
    """An object of the corpus: a primitive in the hand frame, spelt as the corpus file stores it.

    Parameters
    ----------
    kind
        ``"sphere"``, ``"cylinder"`` or ``"box"``.
    size
        Sphere: ``(radius,)``; cylinder: ``(radius, length)``, axis along its local z; box: edge
        lengths along its local x, y, z [m].
    center
        Position of the centre in the hand frame [m]; placement sets its z.
    rpy
        Orientation, roll-pitch-yaw [rad]: pitch pi/2 lays a cylinder across the fingers (along x).
    gap
        Distance to the pre-shaped fingers and palm at which the object is placed [m].
    label
        A name for reports.

    Attributes
    ----------
    shape
        The object as :class:`synergy_kin.grasp.GraspObject` (its geometry and pose).
    """

    kind: str
    size: tuple[float, ...]
    center: tuple[float, float, float]
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gap: float = 0.002
    label: str = ""
    shape: GraspObject = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.kind not in CORPUS_KINDS:
            raise SynergyError(
                f"object kind {self.kind!r} is unknown to the corpus; use {', '.join(CORPUS_KINDS)}"
            )
        if len(self.center) != 3 or not all(math.isfinite(c) for c in self.center):
            raise SynergyError(f"object centre {self.center!r} must be 3 finite numbers [m]")
        if len(self.rpy) != 3 or not all(math.isfinite(a) for a in self.rpy):
            raise SynergyError(f"object rpy {self.rpy!r} must be 3 finite angles [rad]")
        if not (math.isfinite(self.gap) and self.gap >= 0):
            raise SynergyError(f"object gap {self.gap!r} must be a finite distance >= 0 [m]")
        pose = pose_from_xyz_rpy((*self.center, *self.rpy))
        object.__setattr__(self, "shape", GraspObject(self.kind, self.size, pose))

    def half_extents(self) -> np.ndarray:
        """Half sizes of the object's axis-aligned bounding box in the hand frame [m]."""
        rot = np.abs(self.shape.rotation)
        if self.kind == "sphere":
            return np.full(3, float(self.size[0]))
        if self.kind == "cylinder":
            radius, length = self.size
            axis = rot[:, 2]
            return radius * np.sqrt(np.clip(1.0 - axis**2, 0.0, 1.0)) + 0.5 * length * axis
        return rot @ (0.5 * np.asarray(self.size, dtype=float))

    @property
    def is_round(self) -> bool:
        """Whether the fingers meet a surface curved across them (sphere, upright cylinder)."""
        if self.kind == "sphere":
            return True
        return self.kind == "cylinder" and abs(self.shape.rotation[2, 2]) > 0.7

    @property
    def radius(self) -> float:
        """Radius of a round object [m] (for a box: half its smallest edge)."""
        if self.kind == "box":
            return 0.5 * float(min(self.size))
        return float(self.size[0])

    def moved_to(self, z: float) -> CorpusObject:
        """The same object with its centre at height ``z`` [m]."""
        return dataclasses.replace(self, center=(self.center[0], self.center[1], float(z)))


@dataclass(frozen=True)
class Grasp:
    """One posture of the corpus.

    Attributes
    ----------
    object
        The object, as placed.
    q
        The posture, hand joint order [rad].
    contacts
        The fingers touching the object.
    distances
        Each finger's smallest signed distance to the object [m], :data:`FINGERS` order.
    """

    object: CorpusObject
    q: np.ndarray
    contacts: tuple[str, ...]
    distances: np.ndarray


@dataclass(frozen=True)
class PostureCorpus:
    """The grasps kept and the objects dropped, as ``(label, reason)``."""

    joint_names: tuple[str, ...]
    grasps: tuple[Grasp, ...]
    dropped: tuple[tuple[str, str], ...] = ()

    @property
    def postures(self) -> np.ndarray:
        """One posture per row (m x nq), hand joint order [rad]."""
        return np.array([g.q for g in self.grasps], dtype=float).reshape(-1, len(self.joint_names))

    @property
    def labels(self) -> tuple[str, ...]:
        """The label of each grasp's object."""
        return tuple(g.object.label for g in self.grasps)

    def __len__(self) -> int:
        return len(self.grasps)


def _finger_joints(hand) -> np.ndarray:
    """Indices of each finger's four joints in the hand's order, shape (5, 4)."""
    try:
        return np.array(
            [[hand.joint_names.index(f"{f}_j{j}") for j in range(1, 5)] for f in FINGERS]
        )
    except ValueError:
        raise SynergyError(
            f"hand {hand.name!r} lacks the paradigmatic hand's joints thumb_j1 .. little_j4; "
            "generate the corpus with the paradigmatic hand"
        ) from None


class _Scene:
    """The hand's collision geometry and one object (:class:`synergy_kin.grasp.ObjectScene`),
    and the pairs of the hand's own shapes a closing long finger stops at: each of its phalanges
    (links 2-4) against the palm and against the thumb."""

    def __init__(self, hand, obj: CorpusObject) -> None:
        self.hand = hand
        self.scene = ObjectScene(hand, obj.shape)
        objects = self.scene.objects
        joint_owner = {}
        for jid in range(1, hand.model.njoints):
            finger, _, idx = hand.model.names[jid].rpartition("_j")
            if finger in FINGERS and idx.isdigit():
                joint_owner[jid] = (FINGERS.index(finger), int(idx))
        owner = [joint_owner.get(int(g.parentJoint), (-1, 0)) for g in objects]
        self.finger = np.array([f for f, _ in owner])
        self.link = np.array([k for _, k in owner])
        shapes = range(len(objects))
        self.between = [
            (i, j)
            for i in shapes
            if self.finger[i] > 0 and self.link[i] > 1
            for j in shapes
            if self.finger[j] <= 0
        ]
        #: the shapes whose distance to the object places it: the palm and long fingers, and the
        #: thumb's base
        self._clearance = np.flatnonzero((self.finger != 0) | (self.link < 2))
        self.object = obj

    def move_object(self, obj: CorpusObject) -> None:
        """Put ``obj`` (the same shape) in place of the scene's object."""
        self.scene.move_object(obj.shape)
        self.object = obj

    def _distances(self, q: np.ndarray, shapes: np.ndarray) -> np.ndarray:
        self.scene.place(q)
        return self.scene.distances(shapes, math.inf)

    def finger_distances(self, q: np.ndarray) -> np.ndarray:
        """Each finger's smallest signed distance to the object, :data:`FINGERS` order [m]."""
        d = self._distances(q, np.arange(len(self.finger)))
        return np.array([d[self.finger == f].min() for f in range(len(FINGERS))])

    def clearance(self, q: np.ndarray) -> float:
        """Distance between the object and the palm and long fingers [m] (thumb base included)."""
        return float(self._distances(q, self._clearance).min())


def _close(
    scene: _Scene,
    q: np.ndarray,
    joints: np.ndarray,
    fingers: Sequence[int],
    targets: np.ndarray,
    *,
    self_contacts: bool,
) -> np.ndarray:
    """Close ``fingers`` together from ``q`` toward ``targets`` (one row of 4 joints per finger).

    Each finger's joints move on the straight line to the target, the finger's largest change a
    step of :data:`STEP`, along :func:`synergy_kin.grasp.close_hand` (the identity as the
    synergies: a joint-space direction; the targets as its stops): when a phalanx touches the
    object (or, with ``self_contacts``, the palm or the thumb), the finger's joints up to it stop
    and the others go on until they touch with a more distal link or reach their targets.
    Returns the final configuration.
    """
    hand = scene.hand
    rate = np.zeros(hand.nq)
    lower, upper = q.copy(), q.copy()
    for i, f in enumerate(fingers):
        span = targets[i] - q[joints[f]]
        scale = np.abs(span).max()
        rate[joints[f]] = span / scale if scale > 0 else 0.0
        lower[joints[f]] = np.minimum(q[joints[f]], targets[i])
        upper[joints[f]] = np.maximum(q[joints[f]], targets[i])
    if not rate.any():
        return q
    closure = close_hand(
        hand,
        scene.object.shape,
        np.eye(hand.nq),
        rate,
        start=q,
        step=STEP,
        tolerance=CONTACT_RESOLUTION,
        stops=(lower, upper),
        between=scene.between if self_contacts else (),
    )
    return np.array(closure.q, dtype=float)


def _preshape(hand, obj: CorpusObject, joints: np.ndarray) -> np.ndarray:
    """The open posture for ``obj``: long fingers straight and spread, thumb opposed."""
    q = np.zeros(hand.nq)
    center = np.asarray(obj.center, dtype=float)
    half = obj.half_extents()[0]
    spread = BASE_SPREAD + (SPREAD_PER_RADIUS * obj.radius if obj.is_round else 0.0)
    for f in range(1, len(FINGERS)):
        base = hand.frame_position(f"{FINGERS[f]}_link1", q)
        beside = base[0] - np.clip(base[0], center[0] - half, center[0] + half)  # > 0: object at -x
        q[joints[f, 0]] = spread * SPREAD_PATTERN[f - 1] + math.atan2(beside, AIM_REACH)
    thumb = joints[0]
    base = hand.frame_position("thumb_link1", q)
    # joint 1 turns the thumb's flexion plane to the direction (-sin q1, cos q1) of the palm plane
    aim = math.atan2(-(center[0] - base[0]), center[1] - base[1])
    q[thumb[0]] = min(max(aim, THUMB_AIM_RANGE[0]), THUMB_AIM_RANGE[1])
    q[thumb[1:]] = THUMB_PRESHAPE
    return np.clip(q, hand.lower, hand.upper)


def _place(scene: _Scene, obj: CorpusObject, q_open: np.ndarray) -> CorpusObject | None:
    """Raise ``obj`` as near the palm as its gap to the open hand allows (None: no room)."""

    def room(z: float) -> float:
        scene.move_object(obj.moved_to(z))
        return scene.clearance(q_open) - obj.gap

    top = -float(obj.half_extents()[2])  # the object's top at the palm plane
    z = top
    while room(z) < 0:
        z -= 0.001
        if z < LOWEST_PLACEMENT:
            return None
    if z < top:
        lo, hi = z, z + 0.001  # room at lo, none at hi
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if room(mid) >= 0 else (lo, mid)
        z = lo
    placed = obj.moved_to(z)
    scene.move_object(placed)
    return placed


def _thumb_goal(hand, q: np.ndarray, thumb: np.ndarray, center: np.ndarray) -> np.ndarray:
    """The thumb's closing target: through the posture that brings its tip nearest ``center``,
    continued to the joint limits."""
    lower, upper = hand.lower[thumb], hand.upper[thumb]
    start = q[thumb].copy()

    def residual(x: np.ndarray) -> np.ndarray:
        qq = q.copy()
        qq[thumb] = x
        tip = hand.frame_position("thumb_tip", qq)
        return np.concatenate([(tip - center) / 0.01, THUMB_REGULARISATION * (x - start)])

    x0 = np.clip(start, lower + 1e-9, upper - 1e-9)
    nearest = np.clip(least_squares(residual, x0, bounds=(lower, upper)).x, lower, upper)
    direction = nearest - start
    with np.errstate(divide="ignore", invalid="ignore"):
        room = np.where(
            direction > 0,
            (upper - start) / direction,
            np.where(direction < 0, (lower - start) / direction, np.inf),
        )
    t = float(room.min())
    return nearest if not math.isfinite(t) else np.clip(start + t * direction, lower, upper)


def grasp_object(hand, obj: CorpusObject) -> tuple[Grasp | None, str]:
    """Simulate the grasp of ``obj`` by ``hand`` (see the module documentation).

    Parameters
    ----------
    hand
        The paradigmatic hand (:class:`synergy_kin.Hand` with its joints and links).
    obj
        The object, at its nominal position (placement sets its height).

    Returns
    -------
    (grasp, reason)
        The grasp and ``""``, or None and why the grasp is not kept.
    """
    joints = _finger_joints(hand)
    scene = _Scene(hand, obj)
    q = _preshape(hand, obj, joints)
    placed = _place(scene, obj, q)
    if placed is None:
        return None, "no room below the pre-shaped hand"
    thumb = joints[0]
    pre, wide = np.asarray(THUMB_PRESHAPE), np.asarray(THUMB_OPEN)
    for s in np.linspace(0.0, 1.0, 11):
        q[thumb[1:]] = np.clip(pre + s * (wide - pre), hand.lower[thumb[1:]], hand.upper[thumb[1:]])
        if scene.finger_distances(q)[0] >= THUMB_CLEARANCE:
            break
    else:
        return None, "the opened thumb still touches the object"
    goal = _thumb_goal(hand, q, thumb, np.asarray(placed.center))
    q = _close(scene, q, joints, [0], goal[None, :], self_contacts=False)
    fingers = list(range(1, len(FINGERS)))
    fist = np.array([hand.upper[joints[f]] for f in fingers])
    fist[:, 0] = q[joints[fingers, 0]]  # abduction stays
    q_open = q.copy()
    q = _close(scene, q_open, joints, fingers, fist, self_contacts=True)
    dist = scene.finger_distances(q)
    touching = [f for f in fingers if dist[f] < CONTACT_TOL]
    missing = [f for f in fingers if dist[f] >= CONTACT_TOL]
    if touching and missing:
        # a finger that misses the object flexes only as far as its nearest touching neighbour
        flex = slice(1, 4)
        partial = []
        for f in missing:
            n = min(touching, key=lambda t: (abs(t - f), t))
            row = fingers.index(f)
            closure = (q[joints[n, flex]] - q_open[joints[n, flex]]).sum() / (
                fist[fingers.index(n), flex] - q_open[joints[n, flex]]
            ).sum()
            partial.append(q_open[joints[f]] + closure * (fist[row] - q_open[joints[f]]))
        q[joints[missing]] = q_open[joints[missing]]
        q = _close(scene, q, joints, missing, np.array(partial), self_contacts=True)
        dist = scene.finger_distances(q)
    q = np.clip(q, hand.lower, hand.upper)
    contacts = tuple(f for f, d in zip(FINGERS, dist, strict=True) if d < CONTACT_TOL)
    if "thumb" not in contacts:
        return None, "the thumb does not reach the object"
    if len(contacts) - 1 < MIN_FINGERS:
        return None, f"fewer than {MIN_FINGERS} long fingers touch the object"
    return Grasp(placed, q, contacts, dist), ""


def corpus_objects() -> list[CorpusObject]:
    """The objects of the default corpus: graded sizes and positions in front of the palm.

    Spheres (radius 10-35 mm) and cubes (edge 20-50 mm) at three points under the fingers;
    cylinders (radius 10-30 mm) lying across the fingers at two distances from the knuckles and
    turned by +-25 degrees about the palm normal; square bars (20-50 mm) across the fingers;
    upright cylinders (radius 15-35 mm, two heights). Each at gaps of 2 and 12 mm from the hand.
    """
    objects: list[CorpusObject] = []

    def add(kind, size, x, y, rpy=(0.0, 0.0, 0.0), *, gap, name):
        label = f"{name} at ({x * 1e3:.0f}, {y * 1e3:.0f}) mm, gap {gap * 1e3:.0f} mm"
        objects.append(CorpusObject(kind, size, (x, y, 0.0), rpy, gap, label))

    points = ((-0.015, 0.090), (-0.005, 0.080), (0.005, 0.070))
    for gap in (0.002, 0.012):
        for r in (0.010, 0.014, 0.018, 0.022, 0.026, 0.030, 0.035):
            for x, y in points:
                add("sphere", (r,), x, y, gap=gap, name=f"sphere r {r * 1e3:.0f}")
        for a in (0.020, 0.030, 0.040, 0.050):
            for x, y in points:
                add("box", (a, a, a), x, y, gap=gap, name=f"cube {a * 1e3:.0f}")
        for r in (0.010, 0.014, 0.018, 0.022, 0.026, 0.030):
            for y in (0.075, 0.085):
                add(
                    "cylinder",
                    (r, 0.06),
                    0.005,
                    y,
                    (0.0, math.pi / 2, 0.0),
                    gap=gap,
                    name=f"cylinder r {r * 1e3:.0f} across",
                )
            for yaw in (-0.44, 0.44):
                add(
                    "cylinder",
                    (r, 0.06),
                    0.005,
                    0.080,
                    (0.0, math.pi / 2, yaw),
                    gap=gap,
                    name=f"cylinder r {r * 1e3:.0f} turned {math.degrees(yaw):+.0f} deg",
                )
        for a in (0.020, 0.030, 0.040, 0.050):
            add("box", (0.06, a, a), 0.005, 0.080, gap=gap, name=f"bar {a * 1e3:.0f}")
        for r in (0.015, 0.020, 0.025, 0.030, 0.035):
            for h in (0.03, 0.06):
                add(
                    "cylinder",
                    (r, h),
                    -0.005,
                    0.080,
                    gap=gap,
                    name=f"upright cylinder r {r * 1e3:.0f} h {h * 1e3:.0f}",
                )
    return objects


def generate_corpus(hand=None, objects: Sequence[CorpusObject] | None = None) -> PostureCorpus:
    """Simulate the grasps of ``objects`` (default: :func:`corpus_objects`) by ``hand``.

    ``hand`` defaults to the built-in paradigmatic hand.
    """
    if hand is None:
        from synergy_kin.hands import load_hand

        hand = load_hand("paradigmatic")
    _finger_joints(hand)
    grasps, dropped = [], []
    for obj in corpus_objects() if objects is None else objects:
        grasp, why = grasp_object(hand, obj)
        if grasp is None:
            dropped.append((obj.label, why))
        else:
            grasps.append(grasp)
    return PostureCorpus(tuple(hand.joint_names), tuple(grasps), tuple(dropped))
