"""The common hand frame of a hand that has none in its config, estimated from its kinematics.

The common frame is the paradigmatic hand's: y along the extended fingers, z out of the back of
the hand, x = y × z (for a right hand from the thumb side to the little finger; a left hand's x
runs the other way, as its mirror image must). It is estimated at the open posture (every joint
at the value in its range nearest zero): y is the mean direction from the fingers' bases (the
first joint of each finger's own chain) to their tips, the thumb left out; z is opposite to the
motion of the fingertips when each finger's last joint flexes (fingers close toward the palm,
so the back of the hand is the other way), made orthogonal to y. The thumb is the finger named
so (``thumb``, ``th_`` ...) when the URDF names it, else the opposable one: the finger whose
direction is farthest from the others' mean.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from synergy_kin._text import counted
from synergy_kin.hands.model import HandModel
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.hands.tips import TipChoice

__all__ = [
    "estimate_hand_frame",
    "FingerGeometry",
    "finger_geometry",
    "is_thumb_name",
    "own_chain",
]

_THUMB = re.compile(r"thumb|(^|[_\W])th(\d|[_\W]|$|j\d|distal|middle|proximal|tip|base|hub)", re.I)


def is_thumb_name(names: Sequence[str]) -> bool:
    """Whether any of ``names`` (a finger's joints and tip) names a thumb (``thumb``, ``th_``,
    ``thj1``, ``th_distal`` ...)."""
    return any(_THUMB.search(n) for n in names)


@dataclass(frozen=True)
class FingerGeometry:
    """One finger at the open posture, in the model's world coordinates [m].

    Attributes
    ----------
    tip
        Its tip choice (:class:`~synergy_kin.hands.tips.TipChoice`).
    chain
        Its own movable joints, root to tip (:func:`own_chain`).
    base
        The origin of its first own joint.
    tip_position
        Its tip point.
    flexion
        The tip's motion when its last joint flexes [m/rad].
    """

    tip: TipChoice
    chain: tuple[str, ...]
    base: np.ndarray
    tip_position: np.ndarray
    flexion: np.ndarray


def finger_geometry(hand: HandModel) -> list[FingerGeometry]:
    """Every finger of ``hand`` (one per tip choice, in their order) at the open posture."""
    model, data = hand.model, hand.model.createData()
    q_open = open_configuration(hand.lower, hand.upper)
    pin.computeJointJacobians(model, data, hand.to_pinocchio(q_open))
    pin.updateFramePlacements(model, data)
    fingers = []
    for choice in hand.tip_choices:
        fid = model.getFrameId(choice.frame)
        tip = data.oMf[fid].act(np.asarray(choice.offset, dtype=float))
        chain = own_chain(hand, choice.joint)
        base = data.oMi[model.getJointId(chain[0])].translation.copy()
        flexion = _flexion(hand, data, choice, tip, q_open)
        fingers.append(FingerGeometry(choice, tuple(chain), base, tip, flexion))
    return fingers


def estimate_hand_frame(hand: HandModel) -> tuple[np.ndarray, str]:
    """The rotation from the hand's base frame to the common frame (rows: common x, y, z in base
    coordinates), and how it was found. Raises ValueError when the kinematics do not tell (fewer
    than two fingers, or no flexion)."""
    fingers = [  # (names on the chain, base, tip, tip motion of the last joint)
        ([*g.chain, g.tip.frame], g.base, g.tip_position, g.flexion) for g in finger_geometry(hand)
    ]
    if len(fingers) < 2:
        raise ValueError(
            f"{hand.name} has {counted(len(fingers), 'finger')}: a frame needs two or more"
        )
    names = [f[0] for f in fingers]
    dirs = np.array([_unit(f[2] - f[1]) for f in fingers])
    thumbs = [i for i, n in enumerate(names) if is_thumb_name(n)]
    if len(thumbs) == 1:
        thumb, how = thumbs[0], f"the thumb {fingers[thumbs[0]][0][-1]} (by name)"
    else:
        others = [(dirs.sum(axis=0) - d) / (len(dirs) - 1) for d in dirs]
        thumb = int(np.argmin([d @ _unit(m) for d, m in zip(dirs, others, strict=True)]))
        how = f"the thumb {fingers[thumb][0][-1]} (the opposable finger)"
    rest = [i for i in range(len(fingers)) if i != thumb]
    y = _unit(dirs[rest].sum(axis=0))
    closing = np.sum([fingers[i][3] for i in rest], axis=0)
    z = -(closing - (closing @ y) * y)
    if np.linalg.norm(z) < 1e-9:
        raise ValueError(f"{hand.name}: its fingers' last joints do not flex them off their line")
    z = _unit(z)
    x = np.cross(y, z)
    R_world = np.vstack([x, y, z])  # rows in the model's world coordinates
    R = R_world @ hand.base_pose[0]  # rows in the hand's base coordinates
    return R, (
        f"estimated at the open posture: y along {counted(len(rest), 'finger')}, z away from "
        f"their flexion, {how}"
    )


def own_chain(hand: HandModel, last: str) -> list[str]:
    """The finger's own movable joints, root to ``last``: the joints supporting it that support
    no other finger's end."""
    model = hand.model
    ends = {c.joint for c in hand.tip_choices}
    support = [model.names[j] for j in model.supports[model.getJointId(last)] if j > 0]
    shared = set()
    for other in ends - {last}:
        shared |= {model.names[j] for j in model.supports[model.getJointId(other)] if j > 0}
    own = [n for n in support if n not in shared]
    return own or [last]


def _flexion(hand: HandModel, data: pin.Data, choice: object, tip: np.ndarray, q_open: np.ndarray):
    """The tip's motion [m/rad] when the finger's last joint moves from the open posture toward
    the far end of its range (flexion, for the fingers of a hand)."""
    model = hand.model
    joint = model.joints[model.getJointId(choice.joint)]  # type: ignore[attr-defined]
    column = data.J.reshape(6, -1)[:, joint.idx_v]  # a one-joint model gives a flat J
    velocity = column[:3] + np.cross(column[3:], tip)  # the tip's velocity, world axes
    name = choice.joint  # type: ignore[attr-defined]
    if name in hand.joint_names:
        k = hand.joint_names.index(name)
        lo, hi, q0 = hand.lower[k], hand.upper[k], q_open[k]
        sign = 1.0 if hi - q0 >= q0 - lo else -1.0
    else:  # a follower: its leader's range decides, through the multiplier
        mimic = hand.coupling.resolved[name]
        sign = 1.0
        if mimic.leader:
            k = hand.joint_names.index(mimic.leader)
            room = (hand.upper[k] - q_open[k]) - (q_open[k] - hand.lower[k])
            sign = float(np.sign(mimic.multiplier) or 1.0) * (1.0 if room >= 0 else -1.0)
    return sign * velocity


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else v
