"""Which finger is which: each finger of a hand named thumb, index, middle, ring or little from its
kinematics.

The fingers are the hand's tip choices (one per finger end, :mod:`synergy_kin.hands.tips`), each
with its own movable joints (those that move no other finger: :func:`~synergy_kin.hands.frame.
own_chain`), seen at the open posture (:mod:`synergy_kin.hands.frame`). The thumb is

1. the finger whose joints or tip are named so (``thumb``, ``th_`` ...), when exactly one is;
2. else the finger whose base sits clearly proximal to the others' (off the knuckle row, toward
   the wrist along the common frame's y), as a thumb's does;
3. else the opposable finger: the one whose direction is clearly farthest from the others'
   mean (as :func:`~synergy_kin.hands.frame.estimate_hand_frame` finds it).

When none of these tells, no thumb is found and the result says so. The other fingers are
ordered by their bases along the common frame's x (from the thumb side to the little finger), from
the side the thumb is on (the common x's own direction when the thumb sits between them, or
without a thumb), and take the names index, middle, ring, little in turn: a hand with three
fingers besides the thumb has an index, a middle and a ring finger; any more are ``finger_6``,
``finger_7`` .... A left hand, whose common x runs the other way, is named from its thumb's side
all the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from synergy_kin.hands.frame import FingerGeometry, finger_geometry, is_thumb_name
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.ranges import open_configuration

__all__ = [
    "FINGER_NAMES",
    "Finger",
    "HandFingers",
    "name_fingers",
    "point_fingers",
    "paradigmatic_joints",
]

#: The fingers of a human hand, thumb first: the names :func:`name_fingers` gives.
FINGER_NAMES: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")
# How clearly a finger must stand apart to be the thumb (see _thumb): its base ahead of the next
# finger's by this fraction of the bases' spread; its direction's cosine to the others' mean
# below _OPPOSED and this much below the next finger's.
_APART, _OPPOSED, _MARGIN = 0.1, 0.5, 0.2


@dataclass(frozen=True)
class Finger:
    """One finger of a hand.

    Attributes
    ----------
    name
        ``thumb``, ``index``, ``middle``, ``ring``, ``little`` (:data:`FINGER_NAMES`), or
        ``finger_6`` ... for a hand with more.
    tip
        Its tip frame.
    joints
        Its own movable joints (independent and mimic), proximal to distal.
    """

    name: str
    tip: str
    joints: tuple[str, ...]


@dataclass(frozen=True)
class HandFingers:
    """The named fingers of a hand, and what the fingers share.

    Attributes
    ----------
    fingers
        In the hand's tip order.
    thumb_found
        Whether a thumb was found (else the fingers are named along the common x alone).
    how
        How the names were found, for people.
    shared_joints
        The movable joints that move every finger, root to the fingers (an arm's or a wrist's):
        the joints before the fingers branch.
    branch_link
        The link where the fingers branch (the deepest link every finger hangs from).
    """

    fingers: tuple[Finger, ...]
    thumb_found: bool
    how: str
    shared_joints: tuple[str, ...]
    branch_link: str

    def by_name(self) -> dict[str, Finger]:
        """The fingers by their names."""
        return {f.name: f for f in self.fingers}

    def of_joint(self, joint: str) -> Finger | None:
        """The finger that ``joint`` belongs to (None: a joint of the palm or an arm)."""
        return next((f for f in self.fingers if joint in f.joints), None)


def name_fingers(hand: Hand) -> HandFingers:
    """Name the fingers of ``hand`` (see the module docstring).

    Parameters
    ----------
    hand
        The hand; its tip choices are its fingers, its ``hand_frame`` the common frame.

    Returns
    -------
    HandFingers
    """
    geometry = finger_geometry(hand)
    # model world -> the common frame (directions; positions up to a translation)
    to_common = hand.hand_frame @ hand.base_pose[0].T
    bases = np.array([to_common @ g.base for g in geometry]).reshape(-1, 3)
    thumb, how = _thumb(geometry, bases, to_common)
    others = [i for i in range(len(geometry)) if i != thumb]
    x = bases[:, 0]
    side = 1.0
    if thumb is not None and len(others) > 1:
        away = float(np.mean(x[others]) - x[thumb])
        if abs(away) > _APART * float(np.ptp(x[others])):
            side = float(np.sign(away))
    order = sorted(others, key=lambda i: side * x[i])
    names: dict[int, str] = {} if thumb is None else {thumb: "thumb"}
    for k, i in enumerate(order):
        names[i] = FINGER_NAMES[1 + k] if k < 4 else f"finger_{k + 2}"
    fingers = tuple(Finger(names[i], g.tip.frame, tuple(g.chain)) for i, g in enumerate(geometry))
    listed = ", ".join(f"{f.name} {f.tip}" for f in sorted(fingers, key=_rank))
    if thumb is None:
        how = f"no thumb found ({how}): {listed}, named along the common x"
    else:
        how = f"{listed} (the thumb {how}, the others along the common x from its side)"
    shared, branch = _before_the_fingers(hand)
    return HandFingers(fingers, thumb is not None, how, shared, branch)


def point_fingers(hand: Hand, named: HandFingers) -> list[str | None]:
    """The finger each reference point of ``hand`` is on (by the joint that moves it), in point
    order; None for a point on the palm or an arm."""
    model = hand.model
    out = []
    for ref in hand.reference_points:
        joint = str(model.names[model.frames[model.getFrameId(ref.frame)].parentJoint])
        finger = named.of_joint(joint)
        out.append(finger.name if finger is not None else None)
    return out


def paradigmatic_joints(hand: Hand, named: HandFingers) -> dict[str, str | None]:
    """For each independent joint of ``hand`` (the hand's joint order), the paradigmatic hand's
    joint of the same finger that it corresponds to, or None.

    Each finger's revolute joints are paired proximal to distal with the paradigmatic finger's
    ``j1`` (its spread or the thumb's base) to ``j4``; a finger with fewer than four whose first
    joint turns about the same axis as its last (it has no spread joint: every joint flexes it)
    starts at ``j2``. A joint beyond ``j4``, a prismatic joint, a joint of a finger past the fifth
    and a joint of the palm or an arm have none. A template to check, not a measurement.
    """
    axes = _axes_at_open(hand)
    revolute = {j for j, (kind, _) in axes.items() if kind == "revolute"}
    out: dict[str, str | None] = {j: None for j in hand.joint_names}
    for finger in named.fingers:
        if finger.name not in FINGER_NAMES:
            continue
        own = [j for j in finger.joints if j in hand.joint_names and j in revolute]
        if not own:
            continue
        first, last = axes[own[0]][1], axes[finger.joints[-1]][1]
        start = 2 if len(own) < 4 and abs(float(first @ last)) > np.cos(np.radians(20)) else 1
        for k, joint in enumerate(own):
            if start + k <= 4:
                out[joint] = f"{finger.name}_j{start + k}"
    return out


def _axes_at_open(hand: Hand) -> dict[str, tuple[str, np.ndarray]]:
    """Each movable joint's kind (``revolute`` or ``prismatic``) and unit axis in the model's
    world at the open posture (from its Jacobian column: the angular part, or the linear one)."""
    model, data = hand.model, hand.model.createData()
    q_open = hand.to_pinocchio(open_configuration(hand.lower, hand.upper))
    pin.computeJointJacobians(model, data, q_open)
    J = data.J.reshape(6, -1)  # a one-joint model gives a flat J
    out = {}
    for j in range(1, model.njoints):
        joint = model.joints[j]
        if joint.nv != 1:
            continue
        column = J[:, joint.idx_v]
        turns = float(np.linalg.norm(column[3:])) > 1e-9
        out[str(model.names[j])] = (
            ("revolute", _unit(column[3:])) if turns else ("prismatic", _unit(column[:3]))
        )
    return out


def _rank(finger: Finger) -> tuple[int, str]:
    if finger.name in FINGER_NAMES:
        return FINGER_NAMES.index(finger.name), ""
    return len(FINGER_NAMES), finger.name


def _thumb(
    geometry: list[FingerGeometry], bases: np.ndarray, to_common: np.ndarray
) -> tuple[int | None, str]:
    """The thumb's index and how it was found, or None and why none was."""
    named = [i for i, g in enumerate(geometry) if is_thumb_name([*g.chain, g.tip.frame])]
    if len(named) == 1:
        return named[0], "by name"
    if len(geometry) < 2:
        return None, "a single finger"
    n = len(geometry)
    # 2. the base proximal to the others' (smaller common y), clearly ahead of the next finger's
    y = bases[:, 1]
    ahead = np.array([np.mean(np.delete(y, i)) - y[i] for i in range(n)])
    first, second = np.argsort(ahead)[::-1][:2]
    spread = float(np.max(np.ptp(bases[:, :2], axis=0)))
    if ahead[first] > 0 and ahead[first] - ahead[second] > _APART * spread:
        return int(first), "by its base, proximal to the others'"
    # 3. the opposable finger: its direction farthest from the others' mean
    dirs = np.array([_unit(to_common @ (g.tip_position - g.base)) for g in geometry])
    cos = np.array([dirs[i] @ _unit(np.delete(dirs, i, axis=0).mean(axis=0)) for i in range(n)])
    first, second = np.argsort(cos)[:2]
    if cos[first] < _OPPOSED and cos[second] - cos[first] > _MARGIN:
        return int(first), "the opposable finger"
    return None, "no finger is named thumb, set apart or opposed to the others"


def _before_the_fingers(hand: Hand) -> tuple[tuple[str, ...], str]:
    """The movable joints that move every finger's end (root to the fingers), and the deepest
    link every finger hangs from."""
    model = hand.model
    movable = set(hand.joint_names) | set(hand.mimic_joint_names)
    supports = []
    links = []
    for choice in hand.tip_choices:
        joint = model.getJointId(choice.joint)
        supports.append([model.names[j] for j in model.supports[joint] if j > 0])
        links.append(_links_above(model, model.getFrameId(choice.frame)))
    shared = [n for n in supports[0] if n in movable and all(n in s for s in supports[1:])]
    common = [name for name in links[0] if all(name in chain for chain in links[1:])]
    branch = common[0] if common else model.frames[0].name
    return tuple(shared), branch


def _links_above(model: pin.Model, frame: int) -> list[str]:
    """The links (body frames) from ``frame`` up to the root, nearest first."""
    out = []
    while True:
        f = model.frames[frame]
        if f.type == pin.FrameType.BODY:
            out.append(f.name)
        if frame == 0 or f.parentFrame == frame:
            return out
        frame = f.parentFrame


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else v
